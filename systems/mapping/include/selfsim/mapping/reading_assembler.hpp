// ReadingAssembler: a zone's reading vector, taken from a motion-capture frame that holds
// the whole suit's channels (any source, any order). It looks the zone's channels up once
// per channel table (frames of one source share it) and refuses a frame that lacks one of
// them or holds a non-finite value for one, counting each, so the body map is only ever
// given whole readings.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/mocap/mocap_frame.hpp"

namespace selfsim::mapping {

class ReadingAssembler {
 public:
  // `channels`: a zone's (ZoneLayout::channels), at least one. Throws selfsim::Error.
  explicit ReadingAssembler(std::vector<std::string> channels);

  // Fills `out` (one value per channel, in the zone's order) from `frame`; false, with
  // last_problem() saying why, when the frame lacks a channel or holds a NaN or an
  // infinity for one (`out` is then left as it was). Allocates only when the frame's
  // channel table is new, or to word a problem. Throws selfsim::Error when out has the
  // wrong size.
  bool assemble(const mocap::MocapFrame& frame, Eigen::Ref<Eigen::VectorXd> out);

  [[nodiscard]] const std::vector<std::string>& channels() const { return channels_; }
  [[nodiscard]] std::size_t dropped_missing() const { return dropped_missing_; }
  [[nodiscard]] std::size_t dropped_non_finite() const { return dropped_non_finite_; }
  // Why the last refused frame was refused ("" until one is).
  [[nodiscard]] const std::string& last_problem() const { return last_problem_; }

 private:
  void index(const mocap::MocapFrame& frame);

  std::vector<std::string> channels_;
  // Held, not only compared, so that a new table cannot reuse a freed one's address.
  std::shared_ptr<const std::vector<std::string>> table_;
  std::vector<std::size_t> index_;  // per zone channel, its index in table_
  std::size_t first_missing_ = 0;   // the first zone channel table_ lacks; channels_.size(): none
  bool indexed_ = false;
  std::size_t dropped_missing_ = 0;
  std::size_t dropped_non_finite_ = 0;
  std::string last_problem_;
};

}  // namespace selfsim::mapping
