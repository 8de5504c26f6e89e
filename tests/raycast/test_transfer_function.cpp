// ctest-labels: unit
// The transfer function (RENDERING.md §5): clamped outside its end points, steps right-continuous,
// linear in between, the 1024-entry table at d = j/1023, the tracer's linear read of that table at
// d·1023, and the JSON form with its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

const glm::vec4 kX(0.1f, 0.2f, 0.3f, 0.4f), kA(0.9f, 0.0f, 0.5f, 0.25f), kB(0.0f, 1.0f, 0.75f, 0.6f),
    kY(0.3f, 0.3f, 1.0f, 1.0f);

void expectNear(glm::vec4 got, glm::vec4 want, float tolerance, const std::string& what) {
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(got[c], want[c], tolerance) << what << " channel " << c;
  }
}

TEST(TransferFunction, ClampedOutsideTheEndPoints) {
  const TransferFunction tf({ControlPoint{0.2f, kX}, ControlPoint{0.8f, kY}});
  for (const float d : {-10.0f, -0.0f, 0.0f, 0.1f, 0.19999f, 0.2f}) {
    EXPECT_EQ(tf.evaluate(d), kX) << d;
  }
  for (const float d : {0.8f, 0.80001f, 0.9f, 1.0f, 42.0f}) {
    EXPECT_EQ(tf.evaluate(d), kY) << d;
  }
  const TransferFunction::Table t = tf.table();
  EXPECT_EQ(t[0], kX);
  EXPECT_EQ(t[1023], kY);
  for (int j = 0; j <= int(0.2 * 1023); ++j) {
    EXPECT_EQ(t[std::size_t(j)], kX) << j;
  }
  for (int j = int(std::ceil(0.8 * 1023)); j < 1024; ++j) {
    EXPECT_EQ(t[std::size_t(j)], kY) << j;
  }
  // One point: constant everywhere.
  const TransferFunction one({ControlPoint{0.6f, kA}});
  for (const float d : {0.0f, 0.3f, 0.6f, 0.99f, 1.0f}) {
    EXPECT_EQ(one.evaluate(d), kA) << d;
  }
}

TEST(TransferFunction, LinearBetweenPoints) {
  const TransferFunction tf({ControlPoint{0.2f, kX}, ControlPoint{0.6f, kA}, ControlPoint{0.8f, kY}});
  expectNear(tf.evaluate(0.4f), 0.5f * (kX + kA), 1e-6f, "midpoint 0.4");
  expectNear(tf.evaluate(0.3f), 0.75f * kX + 0.25f * kA, 1e-6f, "0.3");
  expectNear(tf.evaluate(0.7f), 0.5f * (kA + kY), 1e-6f, "0.7");
  expectNear(tf.evaluate(0.75f), 0.25f * kA + 0.75f * kY, 1e-6f, "0.75");
  EXPECT_EQ(tf.evaluate(0.6f), kA);
  // Linear: a fine scan has constant differences inside each piece.
  const float h = 1.0f / 512.0f;
  for (float d = 0.25f; d < 0.55f; d += h) {
    const glm::vec4 second = tf.evaluate(d + h) - 2.0f * tf.evaluate(d) + tf.evaluate(d - h);
    expectNear(second, glm::vec4(0.0f), 2e-6f, "second difference at " + std::to_string(d));
  }
}

TEST(TransferFunction, StepsAreRightContinuous) {
  // Two points at 0.5: the later one holds at 0.5 and above, the earlier one is the limit below.
  const TransferFunction tf(
      {ControlPoint{0.0f, kX}, ControlPoint{0.5f, kA}, ControlPoint{0.5f, kB}, ControlPoint{1.0f, kY}});
  EXPECT_EQ(tf.evaluate(0.5f), kB);
  expectNear(tf.evaluate(std::nextafter(0.5f, 0.0f)), kA, 1e-6f, "just below the step");
  expectNear(tf.evaluate(std::nextafter(0.5f, 1.0f)), kB, 1e-6f, "just above the step");
  expectNear(tf.evaluate(0.25f), 0.5f * (kX + kA), 1e-6f, "below the step: X to A");
  expectNear(tf.evaluate(0.75f), 0.5f * (kB + kY), 1e-6f, "above the step: B to Y");

  // Points given out of order: the sort is by density, and equal densities keep their order.
  const TransferFunction shuffled(
      {ControlPoint{1.0f, kY}, ControlPoint{0.5f, kA}, ControlPoint{0.0f, kX}, ControlPoint{0.5f, kB}});
  EXPECT_EQ(shuffled.evaluate(0.5f), kB);
  ASSERT_EQ(shuffled.points().size(), 4u);
  EXPECT_EQ(shuffled.points()[1].rgba, kA);
  EXPECT_EQ(shuffled.points()[2].rgba, kB);

  // Steps at the ends: at 0 and at 1 the later point holds too.
  const TransferFunction ends(
      {ControlPoint{0.0f, kX}, ControlPoint{0.0f, kA}, ControlPoint{1.0f, kB}, ControlPoint{1.0f, kY}});
  EXPECT_EQ(ends.evaluate(0.0f), kA);
  EXPECT_EQ(ends.evaluate(1.0f), kY);
  expectNear(ends.evaluate(0.5f), 0.5f * (kA + kB), 1e-6f, "between the end steps");
  EXPECT_EQ(ends.table()[0], kA);
  EXPECT_EQ(ends.table()[1023], kY);

  // Three points at one density: the last holds.
  const TransferFunction triple({ControlPoint{0.3f, kX}, ControlPoint{0.3f, kA}, ControlPoint{0.3f, kB}});
  EXPECT_EQ(triple.evaluate(0.3f), kB);
  EXPECT_EQ(triple.evaluate(0.1f), kX);
}

TEST(TransferFunction, TableEntryJIsEvaluateAtJOver1023) {
  std::vector<TransferFunction> tfs;
  for (const std::string& name : TransferFunction::presetNames()) tfs.push_back(TransferFunction::preset(name));
  tfs.push_back(TransferFunction(
      {ControlPoint{0.0f, kX}, ControlPoint{0.5f, kA}, ControlPoint{0.5f, kB}, ControlPoint{1.0f, kY}}));
  tfs.push_back(TransferFunction({ControlPoint{0.37f, kA}}));
  for (const TransferFunction& tf : tfs) {
    const TransferFunction::Table t = tf.table();
    ASSERT_EQ(t.size(), 1024u);
    for (int j = 0; j < 1024; ++j) {
      ASSERT_EQ(t[std::size_t(j)], tf.evaluate(float(j) / 1023.0f)) << "entry " << j;
      for (int c = 0; c < 4; ++c) {
        ASSERT_GE(t[std::size_t(j)][c], 0.0f);
        ASSERT_LE(t[std::size_t(j)][c], 1.0f);
      }
    }
  }
}

TEST(TransferFunction, TracerReadsTheTableLinearlyAtDTimes1023) {
  // A hard step at 0.5 between table entries 511 (d = 0.4995) and 512 (d = 0.5005): density 0.5
  // reads x = 511.5, halfway between them, so Maximum gives a = 0.5 (evaluate() would say 1).
  // A half-texel shift (d·1024, or d·1023 + 0.5) would read entry 512 alone.
  const TransferFunction step({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.5f, {0, 0, 0, 0}},
                               ControlPoint{0.5f, {1, 1, 1, 1}}, ControlPoint{1.0f, {1, 1, 1, 1}}});
  const TransferFunction::Table table = step.table();
  EXPECT_EQ(table[511].w, 0.0f);
  EXPECT_EQ(table[512].w, 1.0f);
  struct Case {
    float density, expectedA;
  };
  const Case cases[] = {
      {0.5f, 0.5f}, {511.25f / 1023.0f, 0.25f}, {511.9f / 1023.0f, 0.9f}, {0.49f, 0.0f}, {0.51f, 1.0f}};
  for (const Case& c : cases) {
    const Volume v = test::constantVolume(glm::ivec3(4), c.density);
    for (const Compositing method : {Compositing::Maximum, Compositing::Average}) {
      const Tracer tracer(v, step, test::settingsFor(method, 1.0f));
      const RayValue<float> r = tracer.cast(glm::vec3(-2.0f, 0.1f, 0.0f), glm::vec3(1, 0, 0));
      EXPECT_NEAR(r.A, c.expectedA, 2e-4) << toString(method) << ", density " << c.density;
      EXPECT_NEAR(r.C.x, c.expectedA * c.expectedA, 2e-4) << toString(method) << ", density " << c.density;
    }
  }
  // A smooth TF read between entries: the tracer's colour is the linear mix of the two entries.
  const TransferFunction mri = TransferFunction::preset("mri");
  const TransferFunction::Table t = mri.table();
  for (const float d : {0.1234f, 0.3001f, 0.777f}) {
    const Volume v = test::constantVolume(glm::ivec3(4), d);
    const Tracer tracer(v, mri, test::settingsFor(Compositing::Maximum, 1.0f));
    const RayValue<float> r = tracer.cast(glm::vec3(-2.0f, 0.1f, 0.0f), glm::vec3(1, 0, 0));
    const float x = d * 1023.0f;
    const int j = int(std::floor(x));
    const glm::vec4 want = glm::mix(t[std::size_t(j)], t[std::size_t(j + 1)], x - float(j));
    EXPECT_NEAR(r.A, want.w, 1e-6) << d;
    EXPECT_NEAR(r.C.y, want.y * want.w, 1e-6) << d;
  }
}

TEST(TransferFunction, RejectsBadPoints) {
  EXPECT_THROW(TransferFunction(std::vector<ControlPoint>{}), SceneError);
  EXPECT_THROW(TransferFunction({ControlPoint{1.5f, kA}}), SceneError);
  EXPECT_THROW(TransferFunction({ControlPoint{-0.1f, kA}}), SceneError);
  EXPECT_THROW(TransferFunction({ControlPoint{0.5f, glm::vec4(0, 0, 0, 1.01f)}}), SceneError);
  EXPECT_THROW(TransferFunction({ControlPoint{0.5f, glm::vec4(0, -1e-3f, 0, 0)}}), SceneError);
  EXPECT_THROW(TransferFunction({ControlPoint{std::numeric_limits<float>::quiet_NaN(), kA}}), SceneError);
  EXPECT_THROW(TransferFunction({ControlPoint{0.5f, glm::vec4(std::numeric_limits<float>::infinity())}}), SceneError);
}

TEST(TransferFunction, JsonRoundTripAndErrorsNameTheField) {
  const TransferFunction tf(
      {ControlPoint{0.0f, kX}, ControlPoint{0.5f, kA}, ControlPoint{0.5f, kB}, ControlPoint{1.0f, kY}});
  const TransferFunction back = TransferFunction::fromJson(tf.toJson(), "round trip");
  ASSERT_EQ(back.points().size(), tf.points().size());
  for (std::size_t i = 0; i < tf.points().size(); ++i) {
    EXPECT_EQ(back.points()[i].density, tf.points()[i].density);
    EXPECT_EQ(back.points()[i].rgba, tf.points()[i].rgba);
  }
  EXPECT_EQ(back.table(), tf.table());

  struct Bad {
    const char* json;
    const char* mentions;
  };
  const Bad bad[] = {{"{\"points\": [[0, 0, 0, 0, 0]], \"colour\": 1}", "colour"},
                     {"{\"points\": 3}", "points"},
                     {"{}", "points"},
                     {"{\"points\": []}", "points"},
                     {"{\"points\": [[0, 0, 0, 0, 0], [1, 1, 1, 1]]}", "points[1]"},
                     {"{\"points\": [[0, 0, 0, 0, 0], [1, 1, \"x\", 1, 1]]}", "points[1]"},
                     {"{\"points\": [[0, 0, 0, 0, 0], [0.5, 1, 1, 1, 2]]}", "points[1]"},
                     {"[1, 2]", "tf.json"},
                     {"{\"points\": [[0, 0, 0, 0, 0]", "not valid JSON"}};
  for (const Bad& b : bad) {
    try {
      (void)TransferFunction::fromJson(b.json, "tf.json");
      ADD_FAILURE() << "accepted " << b.json;
    } catch (const SceneError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(b.mentions), std::string::npos) << b.json << " -> " << message;
      EXPECT_NE(message.find("tf.json"), std::string::npos) << message;
    }
  }
}

TEST(TransferFunction, PresetsLoadAndUnknownNamesAreListed) {
  const std::vector<std::string> names = TransferFunction::presetNames();
  for (const char* expected : {"bucky", "engine", "hazelnut", "grey", "mri", "ml", "phantom", "sphere"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const std::string& name : names) {
    EXPECT_NO_THROW((void)TransferFunction::preset(name)) << name;
  }
  const TransferFunction grey = TransferFunction::preset("grey");
  expectNear(grey.evaluate(0.25f), glm::vec4(0.25f), 1e-6f, "grey is a linear ramp");
  try {
    (void)TransferFunction::preset("nope");
    ADD_FAILURE() << "accepted an unknown preset";
  } catch (const SceneError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("nope"), std::string::npos) << message;
    EXPECT_NE(message.find("bucky"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace vvrt
