// SmallVector (markup/small_vector.h) against std::vector: the same random operations on both
// must leave the same elements, inline and on the heap, and construct as many elements as they
// destroy.
#include <doctest/doctest.h>

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "markup/small_vector.h"

using anima::markup::SmallVector;

namespace {

// A string that counts the live instances of its type: a missing destructor call, or a double
// one, shows up as a count that does not return to zero.
struct Counted {
  static inline int live = 0;
  std::string text;
  Counted() { ++live; }
  explicit Counted(std::string t) : text(std::move(t)) { ++live; }
  Counted(const Counted& o) : text(o.text) { ++live; }
  Counted(Counted&& o) noexcept : text(std::move(o.text)) { ++live; }
  Counted& operator=(const Counted&) = default;
  Counted& operator=(Counted&&) noexcept = default;
  ~Counted() { --live; }
  bool operator==(const Counted& o) const { return text == o.text; }
};

struct XorShift {
  uint64_t s;
  uint64_t next() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
  size_t below(size_t n) { return static_cast<size_t>(next() % n); }
};

// Long enough to live on the heap (so that a leak or a use after free is the sanitizer's to see).
std::string value(XorShift& rng) {
  return rng.below(2) ? std::to_string(rng.below(100)) : std::string(20 + rng.below(20), char('a' + rng.below(26)));
}

template <size_t N>
void same(const SmallVector<Counted, N>& got, const std::vector<Counted>& want) {
  REQUIRE(got.size() == want.size());
  CHECK(got.empty() == want.empty());
  CHECK(got.capacity() >= got.size());
  for (size_t i = 0; i < want.size(); ++i) CHECK(got[i].text == want[i].text);
  size_t n = 0;
  for (const Counted& c : got) CHECK(c.text == want[n++].text);
  CHECK(n == want.size());
}

template <size_t N>
void randomOperations(uint64_t seed) {
  XorShift rng{seed};
  {
    SmallVector<Counted, N> v;
    std::vector<Counted> model;
    for (int step = 0; step < 4000; ++step) {
      switch (rng.below(12)) {
        case 0:
        case 1: {
          std::string t = value(rng);
          v.push_back(Counted(t));
          model.push_back(Counted(t));
          break;
        }
        case 2: {
          std::string t = value(rng);
          v.emplace_back(t);
          model.emplace_back(t);
          break;
        }
        case 3:  // an element of the vector itself, also when it has to grow
          if (!model.empty()) {
            const size_t i = rng.below(model.size());
            v.push_back(v[i]);
            model.push_back(Counted(model[i].text));
          }
          break;
        case 4:
          if (!model.empty()) {
            v.pop_back();
            model.pop_back();
          }
          break;
        case 5:
          if (!model.empty()) {
            const size_t a = rng.below(model.size() + 1), b = a + rng.below(model.size() - a + 1);
            auto it = v.erase(v.begin() + a, v.begin() + b);
            model.erase(model.begin() + static_cast<std::ptrdiff_t>(a), model.begin() + static_cast<std::ptrdiff_t>(b));
            CHECK(it == v.begin() + a);
          }
          break;
        case 6: {
          const size_t n = rng.below(2 * N + 3);
          v.resize(n);
          model.resize(n);
          break;
        }
        case 7: {  // copy, then the copy is the one kept
          SmallVector<Counted, N> copy(v);
          same(copy, model);
          v = copy;
          break;
        }
        case 8: {  // move out and back
          SmallVector<Counted, N> moved(std::move(v));
          CHECK(v.empty());
          same(moved, model);
          v = std::move(moved);
          break;
        }
        case 9: {
          SmallVector<Counted, N> other;
          other.push_back(Counted("x"));
          other = v;  // copy assignment over elements
          same(other, model);
          break;
        }
        case 10:
          v.reserve(rng.below(3 * N + 1));
          break;
        case 11:
          if (rng.below(8) == 0) {
            v.clear();
            model.clear();
          }
          break;
      }
      same(v, model);
      if (model.size() > 40) {
        v.clear();
        model.clear();
      }
    }
  }
  CHECK(Counted::live == 0);
}

}  // namespace

TEST_CASE("smallVectorMatchesStdVectorUnderRandomOperations") {
  for (uint64_t seed : {1u, 7u, 12345u, 987654321u}) {
    randomOperations<1>(seed);
    randomOperations<3>(seed);
    randomOperations<4>(seed);
  }
}

TEST_CASE("smallVectorKeepsItsFirstElementsInline") {
  SmallVector<int, 3> v{1, 2, 3};
  const int* inline_data = v.data();
  CHECK(v.capacity() == 3);
  v.push_back(4);  // the fourth moves everything to the heap
  CHECK(v.data() != inline_data);
  CHECK(v.capacity() >= 4);
  SmallVector<int, 3> moved(std::move(v));  // a heap block changes hands without a copy
  CHECK(moved.size() == 4);
  CHECK(v.empty());
  CHECK(v.capacity() == 3);
  std::span<const int> view = moved;
  CHECK(view.size() == 4);
  CHECK(view[3] == 4);
  CHECK(moved == SmallVector<int, 3>{1, 2, 3, 4});
  CHECK_FALSE(moved == SmallVector<int, 3>{1, 2, 3});
  const std::vector<int> from{5, 6};
  SmallVector<int, 3> assigned;
  assigned = from;
  CHECK(assigned == SmallVector<int, 3>{5, 6});
}
