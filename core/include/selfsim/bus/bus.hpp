// The bus: typed, named channels between components. Each channel holds its latest
// value and the events posted during the current tick. Components declare what they
// produce and consume while being configured, so a config whose consumer has no
// producer is refused before the first tick (Bus::wiring_errors).
//
// A channel's type is matched by its mangled name (so that it matches across plugins): a
// type declared in an anonymous namespace is refused (refuse_anonymous_type), since two
// plugins' such types may share a name.
//
// Threading: channels are declared from any thread (hot-added components are set up
// off the tick thread); values are read and written on the tick thread only.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <typeinfo>
#include <vector>

#include "selfsim/util/error.hpp"
#include "selfsim/util/type_name.hpp"

namespace selfsim {

class ChannelBase {
 public:
  ChannelBase(std::string name, std::string type_name) : name_(std::move(name)), type_name_(std::move(type_name)) {}
  virtual ~ChannelBase() = default;
  [[nodiscard]] const std::string& name() const { return name_; }
  // The value type's mangled name; compared by string so it matches across plugins.
  [[nodiscard]] const std::string& type_name() const { return type_name_; }
  virtual void clear_events() = 0;

 private:
  std::string name_;
  std::string type_name_;
};

template <typename T>
class Channel final : public ChannelBase {
 public:
  explicit Channel(std::string name) : ChannelBase(std::move(name), typeid(T).name()) {}

  void publish(T value, std::uint64_t tick) {
    latest_ = std::make_unique<T>(std::move(value));
    updated_tick_ = tick;
    ++version_;
  }
  void post(T event) { events_.push_back(std::move(event)); }
  void clear_events() override { events_.clear(); }

  [[nodiscard]] const T* latest() const { return latest_.get(); }
  [[nodiscard]] std::span<const T> events() const { return events_; }
  [[nodiscard]] std::uint64_t version() const { return version_; }
  [[nodiscard]] std::uint64_t updated_tick() const { return updated_tick_; }

 private:
  std::unique_ptr<T> latest_;
  std::vector<T> events_;
  std::uint64_t version_ = 0;
  std::uint64_t updated_tick_ = 0;
};

// What a producing component holds: publishes the latest value or posts this tick's events.
template <typename T>
class Publisher {
 public:
  Publisher() = default;
  Publisher(Channel<T>* channel, const std::uint64_t* tick) : channel_(channel), tick_(tick) {}
  void publish(T value) { channel_->publish(std::move(value), *tick_); }
  void post(T event) { channel_->post(std::move(event)); }
  [[nodiscard]] bool valid() const { return channel_ != nullptr; }
  [[nodiscard]] const std::string& channel_name() const { return channel_->name(); }

 private:
  Channel<T>* channel_ = nullptr;
  const std::uint64_t* tick_ = nullptr;
};

// What a consuming component holds: reads the latest value and this tick's events.
template <typename T>
class Subscriber {
 public:
  Subscriber() = default;
  explicit Subscriber(const Channel<T>* channel) : channel_(channel) {}
  [[nodiscard]] const T* latest() const { return channel_->latest(); }
  [[nodiscard]] bool has_value() const { return channel_->latest() != nullptr; }
  [[nodiscard]] std::span<const T> events() const { return channel_->events(); }
  // Increases by one with each publish; compare to see whether a value is new.
  [[nodiscard]] std::uint64_t version() const { return channel_->version(); }
  [[nodiscard]] std::uint64_t updated_tick() const { return channel_->updated_tick(); }
  [[nodiscard]] bool valid() const { return channel_ != nullptr; }
  [[nodiscard]] const std::string& channel_name() const { return channel_->name(); }

 private:
  const Channel<T>* channel_ = nullptr;
};

class Bus {
 public:
  struct Endpoint {
    std::string component;
    std::string channel;
    std::string type_name;
    bool optional = false;  // consumers only: may run without a producer
  };

  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  template <typename T>
  [[nodiscard]] Publisher<T> produce(const std::string& component, const std::string& channel) {
    if (in_anonymous_namespace<T>()) {
      refuse_anonymous_type(typeid(T), "component '" + component + "' produces channel '" + channel + "'");
    }
    std::lock_guard lock(mutex_);
    for (const auto& p : producers_) {
      if (p.channel == channel) {
        throw Error("component '" + component + "' produces channel '" + channel + "', which component '" +
                    p.component + "' already produces");
      }
    }
    Channel<T>* typed = channel_for<T>(component, channel);
    producers_.push_back({component, channel, typed->type_name(), false});
    return Publisher<T>(typed, &tick_);
  }

  template <typename T>
  [[nodiscard]] Subscriber<T> consume(const std::string& component, const std::string& channel, bool optional = false) {
    if (in_anonymous_namespace<T>()) {
      refuse_anonymous_type(typeid(T), "component '" + component + "' consumes channel '" + channel + "'");
    }
    std::lock_guard lock(mutex_);
    Channel<T>* typed = channel_for<T>(component, channel);
    consumers_.push_back({component, channel, typed->type_name(), optional});
    return Subscriber<T>(typed);
  }

  // One sentence per consumed channel that no component produces (optional ones excepted).
  [[nodiscard]] std::vector<std::string> wiring_errors() const;
  [[nodiscard]] std::vector<Endpoint> producers() const;
  [[nodiscard]] std::vector<Endpoint> consumers() const;
  [[nodiscard]] std::vector<std::string> channel_names() const;
  // Drops what a component that will not run declared (one whose build failed after it
  // declared some channels): its producer and consumer entries, and the channels that no
  // other component declared, so that a fixed component may declare them again.
  void forget(const std::string& component);

  // Called by the scheduler at each tick boundary: clears the previous tick's events.
  void begin_tick(std::uint64_t tick);
  [[nodiscard]] std::uint64_t tick() const { return tick_; }

 private:
  template <typename T>
  Channel<T>* channel_for(const std::string& component, const std::string& name) {
    auto it = channels_.find(name);
    if (it == channels_.end()) {
      auto channel = std::make_unique<Channel<T>>(name);
      Channel<T>* raw = channel.get();
      channels_.emplace(name, std::move(channel));
      return raw;
    }
    if (it->second->type_name() != typeid(T).name()) {
      throw Error("component '" + component + "' uses channel '" + name + "' with type " + typeid(T).name() +
                  ", but the channel carries " + it->second->type_name());
    }
    return static_cast<Channel<T>*>(it->second.get());
  }

  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<ChannelBase>> channels_;
  std::vector<Endpoint> producers_;
  std::vector<Endpoint> consumers_;
  std::uint64_t tick_ = 0;
};

}  // namespace selfsim
