// markers.hpp — the `markers` tracker: dots found by thresholding in every
// new frame, identities kept by prediction and assignment.
//
// Per new frame: each point predicts
// its position with a constant velocity (px per frame, extrapolated for at
// most `max_extrapolate` frames while it is unseen); dots are assigned to
// points by minimum total squared distance (Hungarian method) inside a gate
// around each prediction. The gate grows by `gate_growth` px per frame a
// point is unseen, up to `max_gate`, so a point hidden for a few frames is
// re-acquired under its own index when its dot reappears near where it went.
// An unassigned point is invalid (occluded, out of the image, or its dot cut
// by the image edge: such dots are not reported at all) and keeps its last
// seen position.
#pragma once

#include "assignment.hpp"
#include "blob_detector.hpp"
#include "initial_points.hpp"

#include "softservo/tracker.hpp"

#include <opencv2/core.hpp>

#include <vector>

namespace softservo::trackers {

// Its parameters, declared once (see `softservo inspect markers`).
struct MarkerSettings {
  double gate;
  double gate_growth;
  double max_gate;
  int max_extrapolate;
  double search_margin;
  int max_blobs;
  InitialPointSettings points;
  BlobSettings blobs;
  static const SettingsSpec<MarkerSettings>& spec();
};

class MarkerTracker : public Tracker {
 public:
  explicit MarkerTracker(const Context& ctx);
  static std::vector<ParamSpec> params();

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame* frame, const TrackContext& ctx, PointSet& s) override;
  // Before init(): the count the config fixes (`initial_points` rows, or `count`),
  // or -1 when only the first frame will tell (the host then checks the
  // feature indices after init).
  int point_count() const override { return initialised_ ? static_cast<int>(tracks_.size()) : expected_k_; }

 private:
  struct Track {
    cv::Point2d pos;         // last seen
    cv::Point2d vel;         // px per frame
    std::int64_t seen = -1;  // frame index when last seen
    int lost = 0;            // new frames since last seen
    bool valid = false;
  };
  // The steps of track(), in order.
  void predict(std::int64_t index);                    // pred_ and gates_ from each track's motion
  void detect_near_predictions(const cv::Mat& image);  // blobs_, without duplicates
  void select_candidates();                            // the blobs inside some gate
  void assign();                                       // match_: each point's candidate or its unseen column
  void update_tracks(std::int64_t index);              // tracks_ from match_
  void publish(PointSet& s) const;

  MarkerSettings settings_;
  bool initialised_ = false;
  int expected_k_ = -1;
  std::string who_;
  double gate_, gate_growth_, max_gate_;
  int max_extrapolate_;
  int max_blobs_;
  double search_margin_;

  std::vector<Track> tracks_;
  std::int64_t last_index_ = -1;
  BlobDetector detector_;
  Assignment assignment_;
  // Scratch, sized at init.
  std::vector<Blob> blobs_;
  std::vector<int> candidates_;  // indices into blobs_ inside some gate
  std::vector<cv::Point2d> pred_;
  std::vector<double> gates_;
  std::vector<double> cost_;
  std::vector<int> match_;
};

}  // namespace softservo::trackers
