#include "bondline/agents/perception/pose_tracker.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "bondline/core/random.hpp"

namespace bondline::perception {
namespace {

Blob3d blobAt(double x, double y, double z) {
  Blob3d blob;
  blob.position_m = Vector3(x, y, z);
  return blob;
}

PoseTrackerParameters parameters(double gate_m = 0.3, int max_unseen_frames = 50) {
  PoseTrackerParameters p;
  p.gate_m = gate_m;
  p.max_unseen_frames = max_unseen_frames;
  return p;
}

TEST(PoseTrackerTest, GivenASecondBlobAppearsThenTheFirstStaysTracked) {
  PoseTracker tracker(parameters());
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5 - 0.01 * k)}).ok());
  const auto first = tracker.current();
  ASSERT_TRUE(first.has_value());
  // The newcomer is larger (comes first in the detector's order) and nearer.
  for (int k = 0; k < 5; ++k) {
    const auto result = tracker.update({blobAt(0.6, 0.1, 1.2), blobAt(0.0, 0.0, 1.45 - 0.01 * k)});
    ASSERT_TRUE(result.ok());
    ASSERT_TRUE(result.value().has_value());
    EXPECT_EQ(result.value()->track_id, first->track_id);
    EXPECT_TRUE(result.value()->seen());
    EXPECT_NEAR(result.value()->blob.position_m.z(), 1.45 - 0.01 * k, 1e-12);
  }
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(PoseTrackerTest, GivenTheTrackedBlobUnseenThenItIsRememberedForNFramesThenDropped) {
  const int unseen_limit = 50;
  PoseTracker tracker(parameters(0.3, unseen_limit));
  ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5)}).ok());
  const int first_id = tracker.current()->track_id;
  for (int k = 1; k <= unseen_limit; ++k) {
    const auto result = tracker.update({});
    ASSERT_TRUE(result.value().has_value()) << "unseen frame " << k;
    EXPECT_EQ(result.value()->track_id, first_id);
    EXPECT_EQ(result.value()->unseen_frames, k);
    EXPECT_FALSE(result.value()->seen());
  }
  EXPECT_FALSE(tracker.update({}).value().has_value());  // unseen frame 51: dropped
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(PoseTrackerTest, GivenTheFirstBlobIsDroppedThenTheSecondTakesOver) {
  PoseTracker tracker(parameters(0.3, 3));
  ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5)}).ok());
  const int first_id = tracker.current()->track_id;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(tracker.update({blobAt(0.8, 0.0, 1.5)}).value()->track_id, first_id);
  const auto result = tracker.update({blobAt(0.8, 0.0, 1.5)});  // the first's fourth unseen frame
  ASSERT_TRUE(result.value().has_value());
  EXPECT_NE(result.value()->track_id, first_id);
  EXPECT_NEAR(result.value()->blob.position_m.x(), 0.8, 1e-12);
}

TEST(PoseTrackerTest, GivenADetectionBeyondTheGateThenItStartsANewTrackInsteadOfMovingTheOld) {
  PoseTracker tracker(parameters(0.2));
  ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5)}).ok());
  const auto result = tracker.update({blobAt(0.25, 0.0, 1.5)});
  ASSERT_TRUE(result.value().has_value());
  EXPECT_NEAR(result.value()->blob.position_m.x(), 0.0, 1e-12);  // the remembered pose
  EXPECT_EQ(result.value()->unseen_frames, 1);
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(PoseTrackerTest, GivenTwoTracksThenEachDetectionGoesToItsNearestTrackWhateverTheOrder) {
  PoseTracker tracker(parameters(0.3));
  ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5), blobAt(0.5, 0.0, 1.5)}).ok());
  ASSERT_TRUE(tracker.update({blobAt(0.52, 0.0, 1.5), blobAt(0.03, 0.0, 1.5)}).ok());
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_NEAR(tracker.tracks()[0].blob.position_m.x(), 0.03, 1e-12);
  EXPECT_NEAR(tracker.tracks()[1].blob.position_m.x(), 0.52, 1e-12);
  EXPECT_EQ(tracker.current()->track_id, tracker.tracks()[0].id);
}

TEST(PoseTrackerTest, GivenANonFiniteDetectionThenTheFrameIsRejectedAndTheTracksAreUnchanged) {
  PoseTracker tracker(parameters());
  ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5)}).ok());
  const auto result = tracker.update({blobAt(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.5)});
  EXPECT_EQ(result.code(), PerceptionCode::invalid_input);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].unseen_frames, 0);
}

// Seeded random frames: a tracked blob moving slowly with jitter, random
// distractors beyond the gate, random misses shorter than the limit: the
// track never changes.
TEST(PoseTrackerTest, GivenJitterDistractorsAndShortMissesThenTheTrackNeverChanges) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RandomStream random(seed, "tracker-test");
    PoseTracker tracker(parameters(0.2, 10));
    ASSERT_TRUE(tracker.update({blobAt(0.0, 0.0, 1.5)}).ok());
    const int id = tracker.current()->track_id;
    int misses = 0;
    for (int k = 1; k < 300; ++k) {
      std::vector<Blob3d> detections;
      const bool miss = misses < 8 && random.uniform(0.0, 1.0) < 0.2;
      misses = miss ? misses + 1 : 0;
      if (random.uniform(0.0, 1.0) < 0.5) detections.push_back(blobAt(random.uniform(0.5, 1.0), 0.3, 1.5));
      if (!miss) detections.push_back(blobAt(0.001 * k + random.gaussian(0.01), random.gaussian(0.01), 1.5));
      const auto result = tracker.update(detections);
      ASSERT_TRUE(result.value().has_value());
      EXPECT_EQ(result.value()->track_id, id) << "seed " << seed << " frame " << k;
    }
  }
}

}  // namespace
}  // namespace bondline::perception
