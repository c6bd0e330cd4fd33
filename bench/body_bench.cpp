// Benchmarks of body/: pose (sample, blend, local-to-model), IK, skinning, morphs. Each has a
// naive reference kernel (straightforward glm code) in the same binary, so figures are ratios.
// Goals: /work/shared/reference/performance.md section 7. Figures: docs/BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <array>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "body/clip.h"
#include "body/dual_quat.h"
#include "body/fk.h"
#include "body/gaze.h"
#include "body/ik.h"
#include "body/morph.h"
#include "body/pose.h"
#include "body/skeleton.h"
#include "body/skinning.h"
#include "body/transform.h"

namespace {

using namespace anima::body;

constexpr int kJoints = 67;
constexpr float kClipDuration = 1.3333f;
constexpr int kKeys = 41;  // 30 Hz

// A 67-joint humanoid-like tree in depth-first order: spine chain, two arms with fingers, legs.
Skeleton makeSkeleton67() {
  Skeleton s;
  std::mt19937 rng(67);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  s.parents.push_back(-1);
  for (int i = 1; i < kJoints; ++i) {
    // Mostly chains: parent is the previous joint, with a branch every 5 joints.
    int p = i - 1;
    if (i % 5 == 0) p = (i * 7) % i / 2;
    s.parents.push_back(static_cast<std::int16_t>(p));
  }
  for (int i = 0; i < kJoints; ++i) {
    s.names.push_back("joint" + std::to_string(i));
    Transform t;
    t.translation = glm::vec3(u(rng), 1.0f + u(rng), u(rng)) * 0.1f;
    t.rotation = glm::normalize(glm::quat(1.0f, 0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng)));
    s.rest_local.push_back(t);
  }
  return s;
}

RawClip makeRawClip(const Skeleton& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  RawClip raw;
  raw.duration_s = kClipDuration;
  raw.joints.resize(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    const glm::vec3 axis = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const float amp = 0.5f * u(rng), phase = 3.0f * u(rng);
    for (int k = 0; k < kKeys; ++k) {
      const float t = kClipDuration * static_cast<float>(k) / (kKeys - 1);
      const glm::quat q = s.rest_local[j].rotation *
                          glm::angleAxis(amp * std::sin(6.2831853f * t / kClipDuration + phase), axis);
      raw.joints[j].rotations.push_back({t, q});
      if (j == 0) raw.joints[j].translations.push_back({t, glm::vec3(0, 1.0f + 0.05f * std::sin(9.0f * t), 0.5f * t)});
    }
    if (j != 0) raw.joints[j].translations.push_back({0.0f, s.rest_local[j].translation});
  }
  return raw;
}

struct PoseSetup {
  Skeleton skeleton = makeSkeleton67();
  Clip clips[3];
  RawClip raws[3];
  PoseSetup() {
    for (int c = 0; c < 3; ++c) {
      raws[c] = makeRawClip(skeleton, 100u + static_cast<unsigned>(c));
      buildClip(raws[c], clips[c]);
    }
  }
};

const PoseSetup& poseSetup() {
  static const PoseSetup s;
  return s;
}

// Per-character state: three contexts, their times, scratch poses, model matrices.
struct Character {
  SamplingContext ctx[3];
  float time_s[3] = {0, 0, 0};
  std::vector<Transform> sampled[3];
  std::vector<Transform> blended;
  std::vector<glm::mat4> model;
  explicit Character(const PoseSetup& s, float phase) {
    for (int c = 0; c < 3; ++c) {
      ctx[c].resize(s.clips[c]);
      sampled[c].resize(kJoints);
      time_s[c] = std::fmod(phase * (1.0f + 0.1f * static_cast<float>(c)), kClipDuration);
    }
    blended.resize(kJoints);
    model.resize(kJoints);
  }
};

void updateCharacter(const PoseSetup& s, Character& ch, float dt) {
  for (int c = 0; c < 3; ++c) {
    float t = ch.time_s[c] + dt;
    if (t > kClipDuration) t -= kClipDuration;
    ch.time_s[c] = t;
    SamplingJob{&s.clips[c], t, &ch.ctx[c], s.skeleton.rest_local, ch.sampled[c], {}}.run();
  }
  const BlendLayer layers[3] = {{ch.sampled[0], 0.5f, {}}, {ch.sampled[1], 0.3f, {}}, {ch.sampled[2], 0.2f, {}}};
  BlendingJob blend;
  blend.layers = layers;
  blend.rest_pose = s.skeleton.rest_local;
  blend.out = ch.blended;
  blend.run();
  LocalToModelJob{s.skeleton.parents, ch.blended, glm::mat4(1.0f), ch.model}.run();
}

// ---- Naive pose: string-keyed hierarchy, linear key search, slerp, recursive mat4 FK ----

struct NaiveJoint {
  std::string parent;
  std::vector<std::string> children;
  Transform rest;
};

struct NaiveSetup {
  std::map<std::string, NaiveJoint> joints;
  std::string root;
  std::map<std::string, std::vector<RotationKey>> rot[3];
  std::map<std::string, std::vector<TranslationKey>> trans[3];
  NaiveSetup() {
    const PoseSetup& s = poseSetup();
    for (int j = 0; j < kJoints; ++j) {
      NaiveJoint& nj = joints[s.skeleton.names[j]];
      nj.rest = s.skeleton.rest_local[j];
      const int p = s.skeleton.parents[j];
      if (p < 0) {
        root = s.skeleton.names[j];
      } else {
        nj.parent = s.skeleton.names[p];
        joints[nj.parent].children.push_back(s.skeleton.names[j]);
      }
      for (int c = 0; c < 3; ++c) {
        rot[c][s.skeleton.names[j]] = s.raws[c].joints[j].rotations;
        trans[c][s.skeleton.names[j]] = s.raws[c].joints[j].translations;
      }
    }
  }
};

const NaiveSetup& naiveSetup() {
  static const NaiveSetup s;
  return s;
}

Transform naiveSample(const NaiveSetup& n, int c, const std::string& name, float t) {
  Transform out = n.joints.at(name).rest;
  const auto& rk = n.rot[c].at(name);
  for (std::size_t k = 0; k + 1 < rk.size(); ++k) {
    if (t >= rk[k].time_s && t <= rk[k + 1].time_s) {
      out.rotation = glm::slerp(rk[k].value, rk[k + 1].value, (t - rk[k].time_s) / (rk[k + 1].time_s - rk[k].time_s));
      break;
    }
  }
  const auto& tk = n.trans[c].at(name);
  if (tk.size() == 1) out.translation = tk[0].value;
  for (std::size_t k = 0; k + 1 < tk.size(); ++k) {
    if (t >= tk[k].time_s && t <= tk[k + 1].time_s) {
      out.translation = glm::mix(tk[k].value, tk[k + 1].value, (t - tk[k].time_s) / (tk[k + 1].time_s - tk[k].time_s));
      break;
    }
  }
  return out;
}

void naiveFk(const NaiveSetup& n, const std::string& name, const glm::mat4& parent, const float* t,
             std::map<std::string, glm::mat4>& out) {
  Transform x[3];
  for (int c = 0; c < 3; ++c) x[c] = naiveSample(n, c, name, t[c]);
  Transform b;
  b.translation = x[0].translation * 0.5f + x[1].translation * 0.3f + x[2].translation * 0.2f;
  b.rotation = glm::slerp(glm::slerp(x[0].rotation, x[1].rotation, 0.375f), x[2].rotation, 0.2f);
  b.scale = n.joints.at(name).rest.scale;
  const glm::mat4 m = parent * glm::translate(glm::mat4(1.0f), b.translation) * glm::mat4_cast(b.rotation) *
                      glm::scale(glm::mat4(1.0f), b.scale);
  out[name] = m;
  for (const std::string& child : n.joints.at(name).children) naiveFk(n, child, m, t, out);
}

void BM_Pose67(benchmark::State& state) {
  const PoseSetup& s = poseSetup();
  Character ch(s, 0.3f);
  for (auto _ : state) {
    updateCharacter(s, ch, 1.0f / 60.0f);
    benchmark::DoNotOptimize(ch.model.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Pose67);

void BM_Pose67_Naive(benchmark::State& state) {
  const NaiveSetup& n = naiveSetup();
  std::map<std::string, glm::mat4> out;
  float t[3] = {0.3f, 0.33f, 0.36f};
  for (auto _ : state) {
    for (float& x : t) x = std::fmod(x + 1.0f / 60.0f, kClipDuration);
    naiveFk(n, n.root, glm::mat4(1.0f), t, out);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Pose67_Naive);

void BM_Pose67x1000(benchmark::State& state) {
  const PoseSetup& s = poseSetup();
  std::mt19937 rng(1000);
  std::uniform_real_distribution<float> u(0.0f, kClipDuration);
  std::vector<Character> chars;
  chars.reserve(1000);
  for (int i = 0; i < 1000; ++i) chars.emplace_back(s, u(rng));
  for (auto _ : state) {
    for (Character& ch : chars) updateCharacter(s, ch, 1.0f / 60.0f);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.counters["us_per_character"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 1000.0 / 1e6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Pose67x1000)->Unit(benchmark::kMicrosecond);

void BM_Pose67x1000_Naive(benchmark::State& state) {
  const NaiveSetup& n = naiveSetup();
  std::mt19937 rng(1000);
  std::uniform_real_distribution<float> u(0.0f, kClipDuration);
  std::vector<std::array<float, 3>> times(1000);
  for (auto& t : times) t = {u(rng), u(rng), u(rng)};
  std::map<std::string, glm::mat4> out;
  for (auto _ : state) {
    for (auto& t : times) {
      for (float& x : t) x = std::fmod(x + 1.0f / 60.0f, kClipDuration);
      naiveFk(n, n.root, glm::mat4(1.0f), t.data(), out);
    }
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.counters["us_per_character"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 1000.0 / 1e6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Pose67x1000_Naive)->Unit(benchmark::kMillisecond);

// ---- IK ----

void BM_TwoBoneIK(benchmark::State& state) {
  TwoBoneIKResult r;
  TwoBoneIKJob job{{0, 1.4f, 0}, {0.3f, 1.38f, 0.02f}, {0.55f, 1.4f, 0.05f}, {0.3f, 1.2f, 0.3f}, {0.2f, 0.8f, -0.5f}, 1.0f, &r};
  float phase = 0.0f;
  for (auto _ : state) {
    phase += 0.01f;
    job.target.z = 0.3f + 0.1f * (phase - std::floor(phase));
    job.run();
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_TwoBoneIK);

// Textbook version: acos for angles, angleAxis, mat4 transforms.
void BM_TwoBoneIK_Naive(benchmark::State& state) {
  glm::vec3 a(0, 1.4f, 0), b(0.3f, 1.38f, 0.02f), c(0.55f, 1.4f, 0.05f), pole(0.2f, 0.8f, -0.5f);
  glm::vec3 target(0.3f, 1.2f, 0.3f);
  float phase = 0.0f;
  for (auto _ : state) {
    phase += 0.01f;
    target.z = 0.3f + 0.1f * (phase - std::floor(phase));
    const float l1 = glm::length(b - a), l2 = glm::length(c - b);
    const float d = glm::clamp(glm::length(target - a), std::fabs(l1 - l2) + 1e-4f, l1 + l2 - 1e-4f);
    const float cur = std::acos(glm::clamp(glm::dot(glm::normalize(a - b), glm::normalize(c - b)), -1.0f, 1.0f));
    const float des = std::acos(glm::clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0f, 1.0f));
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - b));
    const glm::mat4 mid = glm::translate(glm::mat4(1.0f), b) * glm::rotate(glm::mat4(1.0f), cur - des, n) *
                          glm::translate(glm::mat4(1.0f), -b);
    const glm::vec3 c1 = glm::vec3(mid * glm::vec4(c, 1.0f));
    const glm::vec3 from = glm::normalize(c1 - a), to = glm::normalize(target - a);
    const float swing = std::acos(glm::clamp(glm::dot(from, to), -1.0f, 1.0f));
    const glm::mat4 sw = glm::rotate(glm::mat4(1.0f), swing, glm::normalize(glm::cross(from, to)));
    const glm::vec3 b2 = glm::vec3(sw * glm::vec4(b - a, 0.0f));
    const glm::vec3 pb = b2 - to * glm::dot(b2, to), pp = (pole - a) - to * glm::dot(pole - a, to);
    const float sign = glm::dot(glm::cross(pb, pp), to) < 0 ? -1.0f : 1.0f;
    const float swivel = sign * std::acos(glm::clamp(glm::dot(glm::normalize(pb), glm::normalize(pp)), -1.0f, 1.0f));
    const glm::mat4 full = glm::rotate(glm::mat4(1.0f), swivel, to) * sw;
    const glm::vec3 end = a + glm::vec3(full * glm::vec4(c1 - a, 0.0f));
    benchmark::DoNotOptimize(end);
  }
}
BENCHMARK(BM_TwoBoneIK_Naive);

struct Ccd4 {
  glm::quat init[4], rot[4];
  glm::vec3 off[4] = {{0, 0.25f, 0}, {0, 0.25f, 0}, {0, 0.25f, 0}, {0, 0.25f, 0}};
  Ccd4() {
    for (int i = 0; i < 4; ++i) init[i] = glm::angleAxis(0.2f, glm::vec3(1, 0, 0));
  }
};

void BM_CCD4x10(benchmark::State& state) {
  Ccd4 c;
  IkResult res;
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) c.rot[i] = c.init[i];
    IkChain chain{{0, 0, 0}, {1, 0, 0, 0}, c.rot, c.off, {}};
    CcdJob{&chain, {0.4f, 0.5f, 0.3f}, 10, 0.0f, 3.14159265f, &res}.run();
    benchmark::DoNotOptimize(c.rot);
  }
}
BENCHMARK(BM_CCD4x10);

// Full mat4 FK for every joint step, rotation from acos + axis.
void BM_CCD4x10_Naive(benchmark::State& state) {
  Ccd4 c;
  const glm::vec3 target(0.4f, 0.5f, 0.3f);
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) c.rot[i] = c.init[i];
    for (int it = 0; it < 10; ++it) {
      for (int k = 3; k >= 0; --k) {
        glm::mat4 m[5];
        glm::mat4 acc(1.0f);
        for (int i = 0; i < 4; ++i) {
          m[i] = acc * glm::mat4_cast(c.rot[i]);
          acc = m[i] * glm::translate(glm::mat4(1.0f), c.off[i]);
        }
        m[4] = acc;
        const glm::vec3 pk(m[k][3]), end(m[4][3]);
        const glm::vec3 a = glm::normalize(end - pk), b = glm::normalize(target - pk);
        const float angle = std::acos(glm::clamp(glm::dot(a, b), -1.0f, 1.0f));
        if (angle < 1e-5f) continue;
        const glm::vec3 axis_model = glm::normalize(glm::cross(a, b));
        const glm::vec3 axis_local = glm::inverse(glm::mat3(m[k])) * axis_model;
        c.rot[k] = c.rot[k] * glm::angleAxis(angle, glm::normalize(axis_local));
      }
    }
    benchmark::DoNotOptimize(c.rot);
  }
}
BENCHMARK(BM_CCD4x10_Naive);

struct Arm7Setup {
  glm::quat rest[3] = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  glm::vec3 off[3] = {{0, 0.3f, 0}, {0, 0.25f, 0}, {0, 0.08f, 0}};
  Dof dofs[7] = {{0, 0, -3.1f, 3.1f}, {0, 1, -3.1f, 3.1f}, {0, 2, -3.1f, 3.1f}, {1, 0, 0.0f, 2.6f},
                 {2, 0, -1.2f, 1.2f}, {2, 1, -0.5f, 0.5f}, {2, 2, -0.8f, 0.8f}};
  float angles[7];
};

void BM_JacobianArm7(benchmark::State& state) {
  Arm7Setup a;
  IkResult res;
  for (auto _ : state) {
    for (int d = 0; d < 7; ++d) a.angles[d] = d == 3 ? 0.3f : 0.05f;
    DofChain c{{0, 0, 0}, {1, 0, 0, 0}, a.rest, a.off, a.dofs, a.angles};
    JacobianIkJob{&c, {0.25f, 0.3f, 0.2f}, 10, 0.05f, 0.0f, 0.5f, &res}.run();
    benchmark::DoNotOptimize(a.angles);
  }
}
BENCHMARK(BM_JacobianArm7);

// Finite-difference Jacobian with mat4 FK per column, glm::inverse of J J^T + lambda^2 I.
void BM_JacobianArm7_Naive(benchmark::State& state) {
  Arm7Setup a;
  const glm::vec3 target(0.25f, 0.3f, 0.2f);
  auto fk = [&](const float* ang) {
    glm::mat4 m(1.0f);
    int d = 0;
    for (int j = 0; j < 3; ++j) {
      for (; d < 7 && a.dofs[d].joint == j; ++d) {
        glm::vec3 axis(0.0f);
        axis[a.dofs[d].axis] = 1.0f;
        m = m * glm::rotate(glm::mat4(1.0f), ang[d], axis);
      }
      m = m * glm::translate(glm::mat4(1.0f), a.off[j]);
    }
    return glm::vec3(m[3]);
  };
  for (auto _ : state) {
    for (int d = 0; d < 7; ++d) a.angles[d] = d == 3 ? 0.3f : 0.05f;
    for (int it = 0; it < 10; ++it) {
      const glm::vec3 end = fk(a.angles);
      glm::vec3 cols[7];
      for (int d = 0; d < 7; ++d) {
        float p[7];
        for (int i = 0; i < 7; ++i) p[i] = a.angles[i];
        p[d] += 1e-3f;
        cols[d] = (fk(p) - end) / 1e-3f;
      }
      glm::mat3 jjt(0.0025f);
      for (int d = 0; d < 7; ++d) jjt += glm::outerProduct(cols[d], cols[d]);
      const glm::vec3 f = glm::inverse(jjt) * (target - end);
      for (int d = 0; d < 7; ++d) {
        a.angles[d] = glm::clamp(a.angles[d] + glm::dot(cols[d], f), a.dofs[d].min_rad, a.dofs[d].max_rad);
      }
    }
    benchmark::DoNotOptimize(a.angles);
  }
}
BENCHMARK(BM_JacobianArm7_Naive);

struct GazeSetup {
  Skeleton s;
  std::vector<glm::mat4> model;
  GazeSetup() {
    s.names = {"hips", "spine", "chest", "neck", "head"};
    s.parents = {-1, 0, 1, 2, 3};
    s.rest_local.resize(5);
    s.rest_local[0].translation = {0, 1.0f, 0};
    for (int j = 1; j < 5; ++j) s.rest_local[j].translation = {0, 0.15f, 0};
    model.resize(5);
    LocalToModelJob{s.parents, s.rest_local, glm::mat4(1.0f), model}.run();
  }
};

void BM_Gaze4(benchmark::State& state) {
  GazeSetup g;
  std::vector<Transform> local = g.s.rest_local;
  const GazeJoint chain[] = {{1, 0.15f}, {2, 0.2f}, {3, 0.4f}, {4, 1.0f}};
  GazeJob job;
  job.parents = g.s.parents;
  job.model = g.model;
  job.chain = chain;
  job.origin_local = {0, 0.1f, 0.08f};
  job.target = {1.0f, 1.8f, 1.0f};
  job.local = local;
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(local.data());
  }
}
BENCHMARK(BM_Gaze4);

// Recompute the whole mat4 FK after each joint, aim with acos/axis, inverse matrices for local.
void BM_Gaze4_Naive(benchmark::State& state) {
  GazeSetup g;
  const int chain[] = {1, 2, 3, 4};
  const float weights[] = {0.15f, 0.2f, 0.4f, 1.0f};
  const glm::vec3 target(1.0f, 1.8f, 1.0f);
  std::vector<Transform> local;
  std::vector<glm::mat4> model(5);
  for (auto _ : state) {
    local = g.s.rest_local;
    for (int i = 0; i < 4; ++i) {
      LocalToModelJob{g.s.parents, local, glm::mat4(1.0f), model}.run();
      const glm::vec3 origin(model[4] * glm::vec4(0, 0.1f, 0.08f, 1));
      const glm::vec3 fwd = glm::normalize(glm::vec3(model[4] * glm::vec4(0, 0, 1, 0)));
      const glm::vec3 want = glm::normalize(target - origin);
      const float angle = std::acos(glm::clamp(glm::dot(fwd, want), -1.0f, 1.0f)) * weights[i];
      const glm::vec3 axis = glm::normalize(glm::cross(fwd, want));
      const int j = chain[i];
      const glm::mat3 to_local = glm::inverse(glm::mat3(model[j]));
      local[j].rotation = local[j].rotation * glm::angleAxis(angle, glm::normalize(to_local * axis));
    }
    benchmark::DoNotOptimize(local.data());
  }
}
BENCHMARK(BM_Gaze4_Naive);

// ---- Skinning ----

struct SkinSetup {
  int joints = 64;
  std::vector<glm::mat4> mats;
  std::vector<DualQuat> dqs;
  std::vector<glm::vec3> pos, nrm, out_pos, out_nrm;
  std::vector<std::uint16_t> idx;
  std::vector<float> w;
  explicit SkinSetup(std::size_t n) {
    std::mt19937 rng(10000);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int j = 0; j < joints; ++j) {
      const glm::quat q = glm::normalize(glm::quat(1.0f, 0.3f * u(rng), 0.3f * u(rng), 0.3f * u(rng)));
      dqs.push_back(DualQuat::fromRigid(q, glm::vec3(u(rng), u(rng), u(rng))));
      mats.push_back(toMatrix(dqs.back()));
    }
    for (std::size_t v = 0; v < n; ++v) {
      pos.push_back({u(rng), u(rng), u(rng)});
      nrm.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng) + 2.0f)));
      // Neighbouring joints, as on a real mesh (a vertex's bones are close in the hierarchy).
      const int base = static_cast<int>(v * static_cast<std::size_t>(joints) / n);
      float sum = 0.0f, ws[4];
      for (int k = 0; k < 4; ++k) {
        idx.push_back(static_cast<std::uint16_t>((base + k * 3) % joints));
        ws[k] = 0.05f + std::fabs(u(rng));
        sum += ws[k];
      }
      for (float x : ws) w.push_back(x / sum);
    }
    out_pos.resize(n);
    out_nrm.resize(n);
  }
};

void BM_SkinLBS(benchmark::State& state) {
  state.SetLabel(simdLevelName(simdLevel()));  // ANIMA_SIMD=sse2 forces the fallback
  SkinSetup s(static_cast<std::size_t>(state.range(0)));
  SkinningJob job{4, s.mats, s.idx, s.w, s.pos, s.nrm, s.out_pos, s.out_nrm};
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(s.out_pos.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SkinLBS)->Arg(10000);

// Per vertex: glm::mat4 blend with a zero-weight branch, mat4 * vec4, mat3 * normal.
void BM_SkinLBS_Naive(benchmark::State& state) {
  SkinSetup s(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    for (std::size_t v = 0; v < s.pos.size(); ++v) {
      glm::mat4 m(0.0f);
      for (int k = 0; k < 4; ++k) {
        const float wk = s.w[v * 4 + k];
        if (wk > 0.0f) m += s.mats[s.idx[v * 4 + k]] * wk;
      }
      s.out_pos[v] = glm::vec3(m * glm::vec4(s.pos[v], 1.0f));
      s.out_nrm[v] = glm::mat3(m) * s.nrm[v];
    }
    benchmark::DoNotOptimize(s.out_pos.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SkinLBS_Naive)->Arg(10000);

void BM_SkinDQS(benchmark::State& state) {
  state.SetLabel(simdLevelName(simdLevel()));  // ANIMA_SIMD=sse2 forces the fallback
  SkinSetup s(static_cast<std::size_t>(state.range(0)));
  DqSkinningJob job{4, s.dqs, s.idx, s.w, s.pos, s.nrm, s.out_pos, s.out_nrm};
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(s.out_pos.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SkinDQS)->Arg(10000);

// Per vertex: DualQuat struct arithmetic, glm quaternion rotation, translation via conjugate.
void BM_SkinDQS_Naive(benchmark::State& state) {
  SkinSetup s(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    for (std::size_t v = 0; v < s.pos.size(); ++v) {
      const DualQuat& first = s.dqs[s.idx[v * 4]];
      DualQuat b = first * s.w[v * 4];
      for (int k = 1; k < 4; ++k) {
        const DualQuat& q = s.dqs[s.idx[v * 4 + k]];
        const float wk = s.w[v * 4 + k];
        if (wk <= 0.0f) continue;
        b = b + q * (glm::dot(q.real, first.real) < 0.0f ? -wk : wk);
      }
      b = normalize(b);
      s.out_pos[v] = transformPoint(b, s.pos[v]);
      s.out_nrm[v] = transformVector(b, s.nrm[v]);
    }
    benchmark::DoNotOptimize(s.out_pos.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SkinDQS_Naive)->Arg(10000);

// ---- Morphs: 16 dense targets over 3,000 face vertices, P + N deltas ----

struct MorphSetup {
  std::vector<glm::vec3> base, base_n, out, out_n;
  std::vector<std::vector<glm::vec3>> dp, dn;
  std::vector<MorphTargetView> views;
  std::vector<float> weights;
  explicit MorphSetup(std::size_t n, int targets = 16) {
    std::mt19937 rng(16);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    base.resize(n);
    base_n.resize(n);
    for (auto& p : base) p = {u(rng), u(rng), u(rng)};
    for (auto& p : base_n) p = glm::normalize(glm::vec3(u(rng), u(rng), 2.0f));
    dp.resize(static_cast<std::size_t>(targets));
    dn.resize(static_cast<std::size_t>(targets));
    for (int t = 0; t < targets; ++t) {
      for (std::size_t v = 0; v < n; ++v) {
        dp[t].push_back(glm::vec3(u(rng), u(rng), u(rng)) * 0.01f);
        dn[t].push_back(glm::vec3(u(rng), u(rng), u(rng)) * 0.1f);
      }
      views.push_back({{}, dp[t], dn[t]});
      weights.push_back(0.1f + 0.05f * static_cast<float>(t));
    }
    out.resize(n);
    out_n.resize(n);
  }
};

void BM_Morph16(benchmark::State& state) {
  state.SetLabel(simdLevelName(simdLevel()));  // ANIMA_SIMD=sse2 forces the fallback
  MorphSetup m(static_cast<std::size_t>(state.range(0)));
  MorphJob job{m.base, m.base_n, m.views, m.weights, m.out, m.out_n};
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(m.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Morph16)->Arg(3000);

// The same targets quantised to int16 once (QuantizedMorphTargets), the runtime representation.
void BM_Morph16Int16(benchmark::State& state) {
  state.SetLabel(simdLevelName(simdLevel()));  // ANIMA_SIMD=sse2 forces the fallback
  MorphSetup m(static_cast<std::size_t>(state.range(0)));
  QuantizedMorphTargets q;
  if (!quantizeMorphTargets(m.views, m.base.size(), q)) state.SkipWithError("quantize failed");
  QuantizedMorphJob job{&q, m.base, m.base_n, m.weights, m.out, m.out_n};
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(m.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Morph16Int16)->Arg(3000);

// One pass over the output per target, with a weight branch per target.
void BM_Morph16_Naive(benchmark::State& state) {
  MorphSetup m(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    m.out = m.base;
    m.out_n = m.base_n;
    for (std::size_t t = 0; t < m.dp.size(); ++t) {
      if (m.weights[t] == 0.0f) continue;
      for (std::size_t v = 0; v < m.out.size(); ++v) {
        m.out[v] += m.dp[t][v] * m.weights[t];
        m.out_n[v] += m.dn[t][v] * m.weights[t];
      }
    }
    benchmark::DoNotOptimize(m.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Morph16_Naive)->Arg(3000);

}  // namespace
