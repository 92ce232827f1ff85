#include "selfsim/mapping/reading_assembler.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string from(const mocap::MocapFrame& frame) {
  return "the mocap frame at t = " + number(frame.t) + " s" +
         (frame.source.empty() ? std::string() : " from '" + frame.source + "'");
}

}  // namespace

ReadingAssembler::ReadingAssembler(std::vector<std::string> channels) : channels_(std::move(channels)) {
  if (channels_.empty()) throw Error("a reading assembler needs at least one channel");
  index_.resize(channels_.size());
  first_missing_ = channels_.size();
}

void ReadingAssembler::index(const mocap::MocapFrame& frame) {
  table_ = frame.channels;
  indexed_ = true;
  first_missing_ = channels_.size();
  std::unordered_map<std::string_view, std::size_t> position;
  if (table_) {
    for (std::size_t i = 0; i < table_->size(); ++i) position.emplace((*table_)[i], i);
  }
  for (std::size_t k = 0; k < channels_.size(); ++k) {
    auto it = position.find(channels_[k]);
    if (it == position.end()) {
      if (first_missing_ == channels_.size()) first_missing_ = k;
      index_[k] = 0;
    } else {
      index_[k] = it->second;
    }
  }
}

bool ReadingAssembler::assemble(const mocap::MocapFrame& frame, Eigen::Ref<Eigen::VectorXd> out) {
  if (out.size() != static_cast<Eigen::Index>(channels_.size())) {
    throw Error("a reading of " + std::to_string(channels_.size()) + " channels cannot fill a vector of " +
                std::to_string(out.size()));
  }
  if (!indexed_ || frame.channels != table_) index(frame);
  if (first_missing_ < channels_.size()) {
    ++dropped_missing_;
    last_problem_ = from(frame) + " has no channel '" + channels_[first_missing_] + "'";
    return false;
  }
  for (std::size_t k = 0; k < channels_.size(); ++k) {
    const std::size_t i = index_[k];
    if (i >= frame.values.size()) {
      ++dropped_missing_;
      last_problem_ = from(frame) + " names channel '" + channels_[k] + "' but holds only " +
                      std::to_string(frame.values.size()) + " values";
      return false;
    }
    const double value = frame.values[i];
    if (!std::isfinite(value)) {
      ++dropped_non_finite_;
      last_problem_ = from(frame) + " holds " + number(value) + " for channel '" + channels_[k] + "'";
      return false;
    }
  }
  for (std::size_t k = 0; k < channels_.size(); ++k) out[static_cast<Eigen::Index>(k)] = frame.values[index_[k]];
  return true;
}

}  // namespace selfsim::mapping
