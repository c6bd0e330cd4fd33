// A warm realizer frame allocates nothing (STYLE.md, Hot paths; character_frame.h): the global
// operator new and delete are replaced by counting ones. They count only inside a CountScope,
// so the other realizer tests that share this executable see plain malloc and free.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "body/transform.h"
#include "character/default_character.h"
#include "character/rig.h"
#include "markup/diagnostics.h"
#include "realizer/behaviors/compile.h"
#include "realizer/behaviors/gesture_lexicon.h"
#include "realizer/frame/character_frame.h"
#include "realizer/realize.h"
#include "realizer/session.h"

namespace {

// Tests run on one thread; the counters need no atomics.
bool g_counting = false;
long g_allocations = 0;

void* allocate(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocateAligned(std::size_t size, std::align_val_t align) {
  if (g_counting) ++g_allocations;
  const auto a = static_cast<std::size_t>(align);
  // aligned_alloc wants a size that is a multiple of the alignment.
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a + (size == 0 ? a : 0))) return p;
  throw std::bad_alloc();
}

// Allocations made while it lives.
class CountScope {
 public:
  CountScope() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountScope() { g_counting = false; }
  CountScope(const CountScope&) = delete;
  CountScope& operator=(const CountScope&) = delete;
  long allocations() const { return g_allocations; }
};

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t align) { return allocateAligned(size, align); }
void* operator new[](std::size_t size, std::align_val_t align) { return allocateAligned(size, align); }
// The nothrow forms too: every form that allocates must be one of ours, since ours free with
// free() (AddressSanitizer reports a sanitizer's new paired with our delete).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting) ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting) ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  try {
    return allocateAligned(size, align);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  try {
    return allocateAligned(size, align);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace anima;

namespace {

// Every kind of program over 12 s: speech with visemes, gestures on both arms (one coarticulated
// into the next), pointing, gaze and gazeShift, nods and a shake, a headDirectionShift, face
// lexemes over a faceShift, a posture, a walk; idle under all of it.
const char* kDocument = R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="bml1" characterId="anima">
  <speech id="s1" start="0.2"><text>Welcome to my <sync id="t1"/>humble abode. It is <sync id="t2"/>small, but it is mine.</text></speech>
  <gesture id="g1" lexeme="BEAT" mode="RIGHT_HAND" stroke="s1:t1"/>
  <gesture id="g2" lexeme="BEAT" mode="RIGHT_HAND" start="g1:relax"/>
  <gesture id="g3" lexeme="BEAT" mode="BOTH_HANDS" stroke="s1:t2"/>
  <head id="h1" lexeme="NOD" stroke="s1:t1" repetition="2"/>
  <head id="h2" lexeme="SHAKE" start="4.0"/>
  <gaze id="z1" target="left" influence="WAIST" start="0.8" ready="1.5" relax="3.0" end="3.5"/>
  <faceShift id="fs1" lexeme="RAISE_MOUTH_CORNERS" amount="0.3" start="0.1"/>
  <faceLexeme id="f1" lexeme="RAISE_BROWS" amount="0.8" start="0.5" attackPeak="0.8" relax="2.5" end="3.0"/>
  <faceLexeme id="f2" lexeme="JOY" amount="0.6" start="2.0" attackPeak="2.4" relax="4.0" end="4.6"/>
  <speech id="s2" start="6.0"><text>Over there, by the window, is the <sync id="t3"/>library.</text></speech>
  <pointing id="p1" target="right" mode="LEFT_HAND" stroke="s2:t3"/>
  <gazeShift id="zs1" target="right" influence="NECK" start="6.2"/>
  <headDirectionShift id="hd1" target="left" start="8.0"/>
  <posture id="po1" start="8.6" end="9.8"><stance type="SITTING"/></posture>
  <locomotion id="w1" target="bluebox" manner="WALK" start="10.0"/>
</bml>)";

}  // namespace

TEST_SUITE("realizer") {

TEST_CASE("theCountingAllocatorCountsInsideItsScopeOnly") {
  static std::vector<std::string> kept;  // kept, so that no allocation can be optimized away
  kept.clear();
  kept.shrink_to_fit();
  long inside = 0;
  {
    const CountScope scope;
    kept.emplace_back(100, 'x');
    inside = scope.allocations();
  }
  CHECK(inside == 2);  // the vector's buffer and the string's
  kept.emplace_back(100, 'y');
  CHECK(g_allocations == 2);
}

TEST_CASE("aWarmCharacterFrameAllocatesNothing") {
  realizer::Session session;
  session.submit(kDocument, "allocation.bml", ".", 0.0);
  REQUIRE_FALSE(session.hasErrors());
  markup::Diagnostics diagnostics;
  const realizer::CompiledRun run = realizer::compileRun(session.plans(), {}, diagnostics);
  CHECK(run.realized == 16);
  realizer::CharacterPlan plan = realizer::planCharacter(run, 0, 14.0, true, 1);
  REQUIRE_FALSE(plan.face.visemes.empty());
  REQUIRE(plan.face.programs.size() == 3);

  const character::Character& ch = character::defaultCharacter();
  realizer::CharacterFrame cf(ch, realizer::GestureLexicon::builtIn(), {});
  const realizer::CharacterPlan again = plan;
  cf.setPlan(std::move(plan.programs), std::move(plan.face));
  std::vector<body::Transform> local(cf.rig().skeleton.rest_local.size());
  constexpr double kFps = 30.0;
  int f = 0;
  for (; f < 30; ++f) cf.frame(f / kFps);

  float most_viseme = 0.0f, most_brows = 0.0f;
  long allocations = 0;
  {
    const CountScope scope;
    for (; f < 30 + 300; ++f) {
      cf.frame(f / kFps);
      character::toLocal(cf.rig(), cf.pose(), local);
      for (float w : cf.faceWeights().viseme) most_viseme = std::max(most_viseme, w);
      most_brows = std::max(most_brows, cf.faceWeights()[face::Arkit::browInnerUp]);
    }
    allocations = scope.allocations();
  }
  CHECK(allocations == 0);
  // The frames did run the speech and the face programs.
  CHECK(most_viseme > 0.3f);
  CHECK(most_brows > 0.3f);
  // The library's allocations are counted too: a new plan copies its programs.
  long set_plan = 0;
  {
    const CountScope scope;
    cf.setPlan(again.programs, again.face);
    set_plan = scope.allocations();
  }
  CHECK(set_plan > 0);
}

}  // TEST_SUITE
