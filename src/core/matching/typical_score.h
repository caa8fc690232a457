// TypicalScore: the typical score per matched beam of a run's updates, an
// exponential mean over about the last 20 updates. The tracking guard decides
// from it when to search (tracking_guard.h); the filter counts the updates
// whose best match scored far below it (FilterStats::low_score_updates),
// whether the guard is on or not. One definition for both, so that what the
// health signal calls "far below typical" is what the guard reacts to.
//
// About 20 updates: long enough that one poor scan (people, an open door)
// moves it by a twentieth of the drop; short enough to follow the run from a
// room with close walls into a hall whose walls are partly out of range.
#pragma once

namespace rbpf {

class TypicalScore {
 public:
  // Adds an update's score per matched beam (the first one is the mean).
  void observe(double score_fraction) {
    typical_ = observed_ == 0 ? score_fraction : (1.0 - kAlpha) * typical_ + kAlpha * score_fraction;
    ++observed_;
  }
  // Whether an update has been observed (before that there is no typical score).
  bool known() const { return observed_ > 0; }
  double value() const { return typical_; }
  // Whether `score_fraction` is below `ratio` x the typical score; never before one is known.
  bool below(double score_fraction, double ratio) const { return known() && score_fraction < ratio * typical_; }

 private:
  static constexpr double kAlpha = 0.05;  // ~20 updates
  double typical_ = 0.0;
  int observed_ = 0;
};

}  // namespace rbpf
