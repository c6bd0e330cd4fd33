// Channel orders and names against the character module's vocabulary lists.
#include <doctest/doctest.h>

#include "character/face_vocabulary.h"
#include "face/channels.h"

using namespace anima::face;

TEST_SUITE("face") {

TEST_CASE("arkitNamesAndEnumFollowTheCharacterVocabularyOrder") {
  REQUIRE(anima::character::kArkitShapes.size() == kArkitCount);
  for (std::size_t i = 0; i < kArkitCount; ++i) CHECK(arkitName(i) == anima::character::kArkitShapes[i]);
  CHECK(arkitName(index(Arkit::eyeBlinkLeft)) == "eyeBlinkLeft");
  CHECK(arkitName(index(Arkit::jawOpen)) == "jawOpen");
  CHECK(arkitName(index(Arkit::mouthClose)) == "mouthClose");
  CHECK(arkitName(index(Arkit::browInnerUp)) == "browInnerUp");
  CHECK(arkitName(index(Arkit::cheekSquintRight)) == "cheekSquintRight");
  CHECK(index(Arkit::tongueOut) == kArkitCount - 1);
  CHECK(arkitName(kArkitCount).empty());
}

TEST_CASE("visemeNamesFollowTheCharacterMorphNames") {
  REQUIRE(anima::character::kVisemeMorphs.size() == kVisemeCount);
  for (std::size_t i = 0; i < kVisemeCount; ++i) CHECK(visemeName(i) == anima::character::kVisemeMorphs[i]);
  CHECK(visemeName(index(Viseme::ih)) == "viseme_I");
  CHECK(visemeShortName(index(Viseme::ou)) == "ou");
  CHECK(index(Viseme::ou) == kVisemeCount - 1);
  CHECK(visemeName(kVisemeCount).empty());
}

TEST_CASE("channelSidesComeFromTheNames") {
  CHECK(channelSide(Arkit::mouthSmileLeft) == ChannelSide::Left);
  CHECK(channelSide(Arkit::browOuterUpRight) == ChannelSide::Right);
  CHECK(channelSide(Arkit::browInnerUp) == ChannelSide::Center);
  CHECK(channelSide(Arkit::jawLeft) == ChannelSide::Center);
  CHECK(channelSide(Arkit::mouthRight) == ChannelSide::Center);
}

}  // TEST_SUITE
