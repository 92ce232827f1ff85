#include "selfsim/bus/bus.hpp"

#include <algorithm>

#include "selfsim/util/nearest.hpp"

namespace selfsim {

std::vector<std::string> Bus::wiring_errors() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> produced;
  for (const auto& p : producers_) produced.push_back(p.channel);
  std::vector<std::string> errors;
  for (const auto& c : consumers_) {
    if (c.optional) continue;
    bool found = false;
    for (const auto& p : producers_) found = found || p.channel == c.channel;
    if (found) continue;
    std::string sentence =
        "component '" + c.component + "' consumes channel '" + c.channel + "', but no component produces it";
    if (auto near = nearest_name(c.channel, produced)) sentence += " (did you mean '" + *near + "'?)";
    errors.push_back(sentence);
  }
  return errors;
}

std::vector<Bus::Endpoint> Bus::producers() const {
  std::lock_guard lock(mutex_);
  return producers_;
}

std::vector<Bus::Endpoint> Bus::consumers() const {
  std::lock_guard lock(mutex_);
  return consumers_;
}

std::vector<std::string> Bus::channel_names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, channel] : channels_) names.push_back(name);
  return names;
}

void Bus::forget(const std::string& component) {
  std::lock_guard lock(mutex_);
  std::erase_if(producers_, [&](const Endpoint& e) { return e.component == component; });
  std::erase_if(consumers_, [&](const Endpoint& e) { return e.component == component; });
  std::erase_if(channels_, [&](const auto& entry) {
    const auto declares = [&](const Endpoint& e) { return e.channel == entry.first; };
    return std::none_of(producers_.begin(), producers_.end(), declares) &&
           std::none_of(consumers_.begin(), consumers_.end(), declares);
  });
}

void Bus::begin_tick(std::uint64_t tick) {
  std::lock_guard lock(mutex_);
  tick_ = tick;
  for (auto& [name, channel] : channels_) channel->clear_events();
}

}  // namespace selfsim
