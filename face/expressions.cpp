// Expressions as FACS AU sets. Sources:
//   BML 1.0 faceLexeme values: bml-1.0.md §4 (uu-rage BMLFaceLexeme.cs), AUs after vocabularies.md §8.
//   Basic emotions: EMFACS prototypes (Ekman & Friesen 1978; Ekman, Friesen & Hager 2002,
//     Investigator's Guide), as tabled in vocabularies.md §6.
//   OCC emotion names (MPML 2.0e emits them; Ortony, Clore & Collins 1988) rendered with the
//     nearest EMFACS family at the intensity the OCC appraisal suggests.
//   Brow signals in conversation: Ekman 1979 "About brows: emotional and conversational signals";
//     Chovil 1991 "Discourse-oriented facial displays in conversation"; eyebrow flash:
//     Eibl-Eibesfeldt 1972.
//   Smiles: Ekman, Davidson & Friesen 1990 (Duchenne smile 6+12); Ambadar, Cohn & Reed 2009
//     (polite, amused, embarrassed smiles); laughter: Ruch & Ekman 2001.
//   Embarrassment: Keltner 1995 (smile controls 12 with 24/14, gaze and head down). Pride: Tracy &
//     Robins 2004 (small smile; the head tilt is a head behaviour). Awe: Shiota, Campos & Keltner 2003.
//   Confusion, concentration, worry: Rozin & Cohen 2003 (brow lowerer 4 with lid tightener 7).
//   Learning states (boredom, frustration, engagement): Craig, D'Mello, Witherspoon & Graesser 2008.
//   Pain: Prkachin 1992, the PSPI core 4, 6/7, 9/10, 43 (Prkachin & Solomon 2008).
//   Yawn: FACS 2002 codes it 26/27 with 43 and 6; Provine 1986 on its time course.
// Intensity letters follow FACS (A trace .. E maximum, facs.h). Eye-direction AUs (61-64) are left
// out on purpose: gaze owns the eyes, an expression must not fight it.
#include "face/expressions.h"

#include <array>

namespace anima::face {

namespace {

constexpr float level(char letter) {
  return letter == 'A' ? 0.15f : letter == 'B' ? 0.35f : letter == 'C' ? 0.6f : letter == 'D' ? 0.8f : 1.0f;
}
constexpr AuActivation au(std::uint8_t n, char letter) { return {n, Side::Both, level(letter)}; }
constexpr AuActivation L(std::uint8_t n, char letter) { return {n, Side::Left, level(letter)}; }
constexpr AuActivation R(std::uint8_t n, char letter) { return {n, Side::Right, level(letter)}; }

// ---- BML 1.0 faceLexeme (maximum intensity; `amount` scales them) ----
constexpr AuActivation kObliqueBrows[] = {au(1, 'D'), au(4, 'B')};
constexpr AuActivation kRaiseBrows[] = {au(1, 'E'), au(2, 'E')};
constexpr AuActivation kRaiseLeftBrow[] = {L(1, 'E'), L(2, 'E')};
constexpr AuActivation kRaiseRightBrow[] = {R(1, 'E'), R(2, 'E')};
constexpr AuActivation kLowerBrows[] = {au(4, 'E')};
constexpr AuActivation kLowerLeftBrow[] = {L(4, 'E')};
constexpr AuActivation kLowerRightBrow[] = {R(4, 'E')};
constexpr AuActivation kLowerMouthCorners[] = {au(15, 'E')};
constexpr AuActivation kLowerLeftMouthCorner[] = {L(15, 'E')};
constexpr AuActivation kLowerRightMouthCorner[] = {R(15, 'E')};
constexpr AuActivation kRaiseMouthCorners[] = {au(12, 'E')};
constexpr AuActivation kRaiseLeftMouthCorner[] = {L(12, 'E')};
constexpr AuActivation kRaiseRightMouthCorner[] = {R(12, 'E')};
constexpr AuActivation kOpenMouth[] = {au(26, 'E'), au(25, 'C')};
constexpr AuActivation kOpenLips[] = {au(25, 'E')};
constexpr AuActivation kWidenEyes[] = {au(5, 'E')};
constexpr AuActivation kCloseEyes[] = {au(43, 'E')};
constexpr AuActivation kWidenLeftEye[] = {L(5, 'E')};
constexpr AuActivation kWidenRightEye[] = {R(5, 'E')};
constexpr AuActivation kCloseLeftEye[] = {L(43, 'E')};
constexpr AuActivation kCloseRightEye[] = {R(43, 'E')};

// ---- basic emotions (EMFACS prototypes) ----
constexpr AuActivation kJoy[] = {au(6, 'C'), au(12, 'D')};
constexpr AuActivation kSadness[] = {au(1, 'C'), au(4, 'B'), au(15, 'C')};
constexpr AuActivation kAnger[] = {au(4, 'D'), au(5, 'B'), au(7, 'B'), au(23, 'C')};
constexpr AuActivation kFear[] = {au(1, 'D'), au(2, 'C'), au(4, 'B'), au(5, 'D'), au(7, 'B'), au(20, 'C'), au(26, 'B')};
constexpr AuActivation kSurprise[] = {au(1, 'D'), au(2, 'D'), au(5, 'B'), au(26, 'C')};
constexpr AuActivation kDisgust[] = {au(9, 'D'), au(10, 'B'), au(15, 'B'), au(16, 'B')};
constexpr AuActivation kContempt[] = {R(12, 'B'), R(14, 'C')};
constexpr AuActivation kSmile[] = {au(6, 'A'), au(12, 'C')};
constexpr AuActivation kDazed[] = {au(1, 'A'), au(41, 'C'), au(25, 'B'), au(26, 'A')};

// ---- OCC emotions (MPML) ----
constexpr AuActivation kDistress[] = {au(1, 'D'), au(4, 'C'), au(15, 'C'), au(17, 'B')};
constexpr AuActivation kHappyFor[] = {au(1, 'A'), au(2, 'A'), au(6, 'B'), au(12, 'C')};
constexpr AuActivation kGloating[] = {au(6, 'A'), R(12, 'C'), R(14, 'B')};
constexpr AuActivation kResentment[] = {au(4, 'C'), au(7, 'B'), au(23, 'B'), au(24, 'B')};
constexpr AuActivation kPity[] = {au(1, 'C'), au(4, 'B'), au(15, 'A')};
constexpr AuActivation kHope[] = {au(1, 'B'), au(2, 'B'), au(5, 'A'), au(12, 'A')};
constexpr AuActivation kSatisfaction[] = {au(6, 'B'), au(12, 'C'), au(24, 'A')};
constexpr AuActivation kRelief[] = {au(12, 'B'), au(25, 'B'), au(26, 'A'), au(41, 'A')};
constexpr AuActivation kFearsConfirmed[] = {au(1, 'C'), au(4, 'C'), au(5, 'B'), au(15, 'B'), au(20, 'B')};
constexpr AuActivation kDisappointment[] = {au(1, 'B'), au(4, 'B'), au(15, 'C'), au(17, 'B')};
constexpr AuActivation kPride[] = {au(6, 'A'), au(12, 'B'), au(24, 'A')};
constexpr AuActivation kAdmiration[] = {au(1, 'B'), au(2, 'B'), au(5, 'A'), au(12, 'B')};
constexpr AuActivation kShame[] = {au(1, 'B'), au(4, 'B'), au(15, 'B'), au(17, 'B'), au(41, 'B')};
constexpr AuActivation kReproach[] = {au(4, 'C'), au(7, 'B'), au(14, 'A'), au(24, 'B')};
constexpr AuActivation kLiking[] = {au(6, 'B'), au(12, 'C')};
constexpr AuActivation kDisliking[] = {au(4, 'C'), au(9, 'B'), au(10, 'B'), au(15, 'B')};
constexpr AuActivation kGratitude[] = {au(1, 'A'), au(6, 'B'), au(12, 'C')};
constexpr AuActivation kGratification[] = {au(6, 'C'), au(12, 'C'), au(25, 'A')};
constexpr AuActivation kRemorse[] = {au(1, 'C'), au(4, 'C'), au(15, 'C'), au(41, 'B')};

// ---- conversational ----
constexpr AuActivation kThinking[] = {au(4, 'B'), au(7, 'A'), au(17, 'A'), au(24, 'B')};
constexpr AuActivation kDoubt[] = {au(4, 'B'), L(2, 'C'), au(17, 'B'), au(24, 'A')};
constexpr AuActivation kSkepticism[] = {au(4, 'A'), R(2, 'C'), R(14, 'B')};
constexpr AuActivation kAgreement[] = {au(6, 'A'), au(12, 'B')};
constexpr AuActivation kDisagreement[] = {au(4, 'B'), au(15, 'B'), au(17, 'C'), au(24, 'B')};
constexpr AuActivation kInterest[] = {au(1, 'B'), au(2, 'B'), au(5, 'A'), au(25, 'A')};
constexpr AuActivation kAttention[] = {au(1, 'A'), au(2, 'A'), au(5, 'B')};
constexpr AuActivation kEmphasis[] = {au(1, 'C'), au(2, 'C')};
constexpr AuActivation kQuestion[] = {au(1, 'C'), au(2, 'C'), au(5, 'A')};
constexpr AuActivation kGreeting[] = {au(1, 'D'), au(2, 'D'), au(6, 'B'), au(12, 'C')};
constexpr AuActivation kListening[] = {au(6, 'A'), au(12, 'A')};
constexpr AuActivation kPoliteSmile[] = {au(12, 'C')};
constexpr AuActivation kDuchenneSmile[] = {au(6, 'C'), au(12, 'D')};
constexpr AuActivation kLaugh[] = {au(6, 'D'), au(12, 'E'), au(25, 'D'), au(26, 'C')};
constexpr AuActivation kGrin[] = {au(6, 'B'), au(12, 'D'), au(25, 'C')};
constexpr AuActivation kSmirk[] = {R(12, 'B'), R(14, 'C')};
constexpr AuActivation kEmbarrassment[] = {au(12, 'B'), au(14, 'A'), au(24, 'B')};
constexpr AuActivation kApology[] = {au(1, 'C'), au(4, 'A'), au(12, 'A'), au(24, 'A')};
constexpr AuActivation kSympathy[] = {au(1, 'C'), au(4, 'B'), au(12, 'A')};
constexpr AuActivation kEncouragement[] = {au(1, 'B'), au(2, 'B'), au(6, 'B'), au(12, 'C')};
constexpr AuActivation kWarning[] = {au(4, 'C'), au(5, 'B'), au(7, 'A'), au(24, 'B')};
constexpr AuActivation kDismissal[] = {L(14, 'C'), au(17, 'B'), au(2, 'A')};

// ---- cognitive ----
constexpr AuActivation kConfusion[] = {au(4, 'C'), au(7, 'B'), au(14, 'A')};
constexpr AuActivation kConcentration[] = {au(4, 'C'), au(7, 'B'), au(24, 'B')};
constexpr AuActivation kWorry[] = {au(1, 'C'), au(4, 'C'), au(20, 'A'), au(24, 'B')};
constexpr AuActivation kRealization[] = {au(1, 'C'), au(2, 'C'), au(5, 'B'), au(25, 'B'), au(26, 'A')};
constexpr AuActivation kUnderstanding[] = {au(1, 'A'), au(2, 'A'), au(12, 'B')};
constexpr AuActivation kRecall[] = {au(4, 'A'), au(14, 'A'), au(17, 'B')};
constexpr AuActivation kCuriosity[] = {au(1, 'B'), au(2, 'B'), au(5, 'A'), au(12, 'A')};
constexpr AuActivation kBoredom[] = {au(15, 'A'), au(41, 'C')};
constexpr AuActivation kDetermination[] = {au(4, 'B'), au(7, 'B'), au(17, 'C'), au(24, 'C')};
constexpr AuActivation kDisbelief[] = {au(1, 'C'), au(2, 'C'), au(5, 'A'), au(15, 'B'), au(17, 'A')};

// ---- affective (beyond the six) ----
constexpr AuActivation kAwe[] = {au(1, 'C'), au(2, 'C'), au(5, 'B'), au(26, 'B')};
constexpr AuActivation kFrustration[] = {au(4, 'C'), au(7, 'C'), au(17, 'B'), au(23, 'C')};
constexpr AuActivation kAnnoyance[] = {au(4, 'B'), au(7, 'B'), au(23, 'B')};
constexpr AuActivation kRage[] = {au(4, 'E'), au(5, 'D'), au(7, 'D'), au(10, 'C'), au(23, 'D'), au(25, 'B')};
constexpr AuActivation kTerror[] = {au(1, 'E'), au(2, 'D'), au(4, 'C'), au(5, 'E'), au(20, 'D'), au(25, 'C'), au(26, 'D')};
constexpr AuActivation kShock[] = {au(1, 'E'), au(2, 'E'), au(5, 'E'), au(27, 'C')};
constexpr AuActivation kGrief[] = {au(1, 'D'), au(4, 'C'), au(6, 'B'), au(15, 'D'), au(17, 'C')};
constexpr AuActivation kAnxiety[] = {au(1, 'B'), au(4, 'B'), au(20, 'B'), au(24, 'B')};
constexpr AuActivation kAmusement[] = {au(6, 'C'), au(12, 'C'), au(25, 'B'), au(26, 'A')};
constexpr AuActivation kRelaxed[] = {au(12, 'B'), au(41, 'B')};
constexpr AuActivation kShyness[] = {au(12, 'A'), au(14, 'A'), au(24, 'A'), au(41, 'A')};

// ---- physical ----
constexpr AuActivation kPain[] = {au(4, 'C'), au(6, 'C'), au(7, 'C'), au(9, 'B'), au(10, 'B'), au(20, 'B'), au(25, 'A'), au(43, 'B')};
constexpr AuActivation kWince[] = {au(4, 'C'), au(6, 'D'), au(7, 'D'), au(9, 'C'), au(20, 'C')};
constexpr AuActivation kTiredness[] = {au(15, 'A'), au(25, 'A'), au(41, 'D')};
constexpr AuActivation kYawn[] = {au(1, 'A'), au(6, 'B'), au(26, 'E'), au(27, 'C'), au(43, 'C')};
constexpr AuActivation kEffort[] = {au(4, 'C'), au(6, 'B'), au(7, 'D'), au(20, 'D'), au(23, 'C'), au(24, 'C')};
constexpr AuActivation kCold[] = {au(7, 'A'), au(20, 'B'), au(24, 'C'), au(28, 'A')};
constexpr AuActivation kNausea[] = {au(9, 'C'), au(10, 'B'), au(15, 'C'), au(17, 'B'), au(25, 'A')};
constexpr AuActivation kKiss[] = {au(18, 'E'), au(22, 'B')};
constexpr AuActivation kPuff[] = {au(18, 'B'), au(24, 'A'), au(34, 'E')};
constexpr AuActivation kSquint[] = {au(7, 'B'), au(44, 'D')};
constexpr AuActivation kWink[] = {L(6, 'B'), L(12, 'B'), L(46, 'E')};
constexpr AuActivation kTongueOut[] = {au(19, 'D'), au(25, 'C')};

constexpr std::string_view kBml = "bml", kBmlExt = "bml-ext", kEmotion = "emotion", kConv = "conversational",
                           kCog = "cognitive", kAff = "affective", kPhys = "physical";

constexpr Expression kExpressions[] = {
    {"OBLIQUE_BROWS", kBml, "BML 1.0; inner brows up and together, AU1+4", kObliqueBrows},
    {"RAISE_BROWS", kBml, "BML 1.0; AU1+2", kRaiseBrows},
    {"RAISE_LEFT_BROW", kBml, "BML 1.0; L1+L2", kRaiseLeftBrow},
    {"RAISE_RIGHT_BROW", kBml, "BML 1.0; R1+R2", kRaiseRightBrow},
    {"LOWER_BROWS", kBml, "BML 1.0; AU4", kLowerBrows},
    {"LOWER_LEFT_BROW", kBml, "BML 1.0; L4", kLowerLeftBrow},
    {"LOWER_RIGHT_BROW", kBml, "BML 1.0; R4", kLowerRightBrow},
    {"LOWER_MOUTH_CORNERS", kBml, "BML 1.0; AU15", kLowerMouthCorners},
    {"LOWER_LEFT_MOUTH_CORNER", kBml, "BML 1.0; L15", kLowerLeftMouthCorner},
    {"LOWER_RIGHT_MOUTH_CORNER", kBml, "BML 1.0; R15", kLowerRightMouthCorner},
    {"RAISE_MOUTH_CORNERS", kBml, "BML 1.0; AU12", kRaiseMouthCorners},
    {"RAISE_RIGHT_MOUTH_CORNER", kBml, "BML 1.0; R12", kRaiseRightMouthCorner},
    {"RAISE_LEFT_MOUTH_CORNER", kBml, "BML 1.0; L12", kRaiseLeftMouthCorner},
    {"OPEN_MOUTH", kBml, "BML 1.0; AU26+25", kOpenMouth},
    {"OPEN_LIPS", kBml, "BML 1.0; AU25", kOpenLips},
    {"WIDEN_EYES", kBml, "BML 1.0; AU5", kWidenEyes},
    {"CLOSE_EYES", kBml, "BML 1.0; AU43", kCloseEyes},
    {"WIDEN_LEFT_EYE", kBmlExt, "one-sided WIDEN_EYES; L5", kWidenLeftEye},
    {"WIDEN_RIGHT_EYE", kBmlExt, "one-sided WIDEN_EYES; R5", kWidenRightEye},
    {"CLOSE_LEFT_EYE", kBmlExt, "one-sided CLOSE_EYES; L43", kCloseLeftEye},
    {"CLOSE_RIGHT_EYE", kBmlExt, "one-sided CLOSE_EYES; R43", kCloseRightEye},

    {"JOY", kEmotion, "happiness, EMFACS 6+12 (FML expr, MPML)", kJoy},
    {"HAPPY", kEmotion, "as JOY (VHML EML, VRM preset)", kJoy},
    {"HAPPINESS", kEmotion, "as JOY", kJoy},
    {"SADNESS", kEmotion, "EMFACS 1+4+15 (FML expr)", kSadness},
    {"SAD", kEmotion, "as SADNESS (VHML EML)", kSadness},
    {"ANGER", kEmotion, "EMFACS 4+5+7+23 (FML expr, MPML)", kAnger},
    {"ANGRY", kEmotion, "as ANGER (VHML EML)", kAnger},
    {"FEAR", kEmotion, "EMFACS 1+2+4+5+7+20+26", kFear},
    {"AFRAID", kEmotion, "as FEAR (VHML EML)", kFear},
    {"SURPRISE", kEmotion, "EMFACS 1+2+5B+26", kSurprise},
    {"SURPRISED", kEmotion, "as SURPRISE (VHML EML)", kSurprise},
    {"DISGUST", kEmotion, "EMFACS 9+15+16 with 10", kDisgust},
    {"DISGUSTED", kEmotion, "as DISGUST (VHML EML)", kDisgust},
    {"CONTEMPT", kEmotion, "EMFACS R12A+R14A, raised one step so that it reads on a model", kContempt},
    {"NEUTRAL", kEmotion, "no action (VHML EML neutral); as a faceShift it returns the face to rest", {}},
    {"SMILE", kEmotion, "FML expr smile; 12 with a trace of 6", kSmile},
    {"CONFUSED", kCog, "VHML EML; as CONFUSION", kConfusion},
    {"DAZED", kAff, "VHML EML; blank stare: lids drooping (41), lips parted (25, 26)", kDazed},

    {"DISTRESS", kAff, "OCC; sadness family 1+4+15+17", kDistress},
    {"HAPPY_FOR", kAff, "OCC; joy with a brow raise", kHappyFor},
    {"GLOATING", kAff, "OCC; one-sided smile with dimpler (R12+R14)", kGloating},
    {"RESENTMENT", kAff, "OCC; controlled anger 4+7+23+24", kResentment},
    {"PITY", kAff, "OCC; oblique brows 1+4, corners slightly down", kPity},
    {"SORRY_FOR", kAff, "OCC; as PITY", kPity},
    {"HOPE", kAff, "OCC; raised brows with a slight smile", kHope},
    {"SATISFACTION", kAff, "OCC; closed smile 6+12+24", kSatisfaction},
    {"RELIEF", kAff, "OCC; smile, lips parted, lids relaxed", kRelief},
    {"FEARS_CONFIRMED", kAff, "OCC; fear brows with corners down", kFearsConfirmed},
    {"DISAPPOINTMENT", kAff, "OCC; sadness family 1+4+15+17", kDisappointment},
    {"PRIDE", kAff, "OCC; small smile (Tracy & Robins 2004; head tilt is a head behaviour)", kPride},
    {"ADMIRATION", kAff, "OCC; raised brows, widened eyes, smile", kAdmiration},
    {"SHAME", kAff, "OCC; sadness brows, lids lowered (Keltner 1995)", kShame},
    {"REPROACH", kAff, "OCC; lowered brows, lips pressed", kReproach},
    {"LIKING", kAff, "OCC; Duchenne smile", kLiking},
    {"LOVE", kAff, "as LIKING", kLiking},
    {"DISLIKING", kAff, "OCC; anger-disgust blend 4+9+10+15", kDisliking},
    {"HATE", kAff, "as DISLIKING", kDisliking},
    {"GRATITUDE", kAff, "OCC; warm smile 1+6+12", kGratitude},
    {"GRATIFICATION", kAff, "OCC; smile with lips parted", kGratification},
    {"REMORSE", kAff, "OCC; sadness 1+4+15, lids lowered", kRemorse},

    {"THINKING", kConv, "brow lowering for mental effort (Ekman 1979), lips pressed", kThinking},
    {"DOUBT", kConv, "one brow up, chin raised, lips pressed (Ekman 1979)", kDoubt},
    {"SKEPTICISM", kConv, "one brow up with a one-sided dimpler", kSkepticism},
    {"AGREEMENT", kConv, "listener smile (Chovil 1991)", kAgreement},
    {"DISAGREEMENT", kConv, "lowered brows, chin raised, corners down", kDisagreement},
    {"INTEREST", kConv, "brows raised, eyes widened, lips parted (Ekman 1979)", kInterest},
    {"ATTENTION", kConv, "upper lids raised, brows up a little", kAttention},
    {"EMPHASIS", kConv, "brow raise as a baton (Ekman 1979; Chovil 1991)", kEmphasis},
    {"QUESTION", kConv, "brow raise as a question marker (Ekman 1979)", kQuestion},
    {"GREETING", kConv, "eyebrow flash with a smile (Eibl-Eibesfeldt 1972)", kGreeting},
    {"LISTENING", kConv, "back-channel smile (Chovil 1991)", kListening},
    {"POLITE_SMILE", kConv, "12 without 6 (Ekman, Davidson & Friesen 1990; Ambadar et al. 2009)", kPoliteSmile},
    {"DUCHENNE_SMILE", kConv, "6+12 (Ekman, Davidson & Friesen 1990)", kDuchenneSmile},
    {"LAUGH", kConv, "6+12+25+26 (Ruch & Ekman 2001)", kLaugh},
    {"GRIN", kConv, "broad smile, lips apart", kGrin},
    {"SMIRK", kConv, "one-sided smile with dimpler", kSmirk},
    {"EMBARRASSMENT", kConv, "smile controlled by 24 and 14 (Keltner 1995)", kEmbarrassment},
    {"APOLOGY", kConv, "oblique brows with a closed-mouth smile", kApology},
    {"SYMPATHY", kConv, "oblique brows 1+4 with a trace of smile", kSympathy},
    {"ENCOURAGEMENT", kConv, "raised brows with a Duchenne smile", kEncouragement},
    {"WARNING", kConv, "lowered brows, widened eyes, lips pressed", kWarning},
    {"DISMISSAL", kConv, "one-sided dimpler with chin raise", kDismissal},

    {"CONFUSION", kCog, "4+7 (Rozin & Cohen 2003), a trace of 14", kConfusion},
    {"CONCENTRATION", kCog, "4+7 with lips pressed (Rozin & Cohen 2003)", kConcentration},
    {"WORRY", kCog, "1+4 brows, lips pressed and stretched (Rozin & Cohen 2003)", kWorry},
    {"REALIZATION", kCog, "sudden brow raise and jaw drop, surprise family", kRealization},
    {"UNDERSTANDING", kCog, "brows up a little with a slight smile", kUnderstanding},
    {"RECALL", kCog, "slight brow lowering, chin raised", kRecall},
    {"CURIOSITY", kCog, "raised brows, eyes widened, trace of smile", kCuriosity},
    {"BOREDOM", kCog, "lids drooping, corners down (Craig et al. 2008)", kBoredom},
    {"DETERMINATION", kCog, "lowered brows, chin raised, lips pressed", kDetermination},
    {"DISBELIEF", kCog, "raised brows with corners down", kDisbelief},

    {"AWE", kAff, "1+2+5+26 (Shiota, Campos & Keltner 2003)", kAwe},
    {"FRUSTRATION", kAff, "anger family 4+7+23 with 17", kFrustration},
    {"ANNOYANCE", kAff, "anger family at low intensity", kAnnoyance},
    {"RAGE", kAff, "anger at maximum, EMFACS variant with 10+25", kRage},
    {"TERROR", kAff, "fear at maximum", kTerror},
    {"SHOCK", kAff, "surprise at maximum with 27", kShock},
    {"GRIEF", kAff, "sadness at high intensity with 6 and 17", kGrief},
    {"ANXIETY", kAff, "fear brows with lips stretched and pressed", kAnxiety},
    {"AMUSEMENT", kAff, "smile, mouth open (Ambadar et al. 2009)", kAmusement},
    {"RELAXED", kAff, "slight smile, lids relaxed (VRM relaxed preset)", kRelaxed},
    {"SHYNESS", kAff, "controlled smile, lids lowered", kShyness},

    {"PAIN", kPhys, "PSPI core 4+6+7+9+10+43 (Prkachin 1992) with 20+25", kPain},
    {"WINCE", kPhys, "brief pain: 4+6+7+9+20", kWince},
    {"TIREDNESS", kPhys, "lids drooping (41), slack mouth", kTiredness},
    {"TIRED", kPhys, "as TIREDNESS", kTiredness},
    {"SLEEPY", kPhys, "as TIREDNESS", kTiredness},
    {"YAWN", kPhys, "26/27 with 43 and 6 (FACS 2002; Provine 1986)", kYawn},
    {"EFFORT", kPhys, "strain: 4+7+20+23+24", kEffort},
    {"COLD", kPhys, "lips stretched and pressed", kCold},
    {"NAUSEA", kPhys, "disgust family 9+10+15+17", kNausea},
    {"KISS", kPhys, "lip pucker 18 with funneler 22", kKiss},
    {"PUFF", kPhys, "cheek puff 34", kPuff},
    {"SQUINT", kPhys, "44 with 7 (bright light)", kSquint},
    {"WINK", kPhys, "left-eye wink 46 with a one-sided smile", kWink},
    {"TONGUE_OUT", kPhys, "tongue show 19, lips apart", kTongueOut},
};

constexpr char upper(char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; }
constexpr char fold(char c) { return c == '-' || c == ' ' ? '_' : upper(c); }

constexpr bool sameName(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (fold(a[i]) != fold(b[i])) return false;
  return true;
}

constexpr bool uniqueNames() {
  for (std::size_t i = 0; i < std::size(kExpressions); ++i)
    for (std::size_t j = i + 1; j < std::size(kExpressions); ++j)
      if (sameName(kExpressions[i].name, kExpressions[j].name)) return false;
  return true;
}
static_assert(uniqueNames(), "two expressions share a name");

}  // namespace

const Expression* findExpression(std::string_view name) {
  for (const Expression& e : kExpressions)
    if (sameName(e.name, name)) return &e;
  return nullptr;
}

std::span<const Expression> expressions() { return kExpressions; }

}  // namespace anima::face
