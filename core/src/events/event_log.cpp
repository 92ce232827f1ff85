#include "selfsim/events/event_log.hpp"

#include <cstdio>

#include "selfsim/util/error.hpp"

namespace selfsim {

std::string Event::to_json_line() const {
  nlohmann::ordered_json line;
  line["t"] = t;
  line["type"] = type;
  line["source"] = source;
  line["payload"] = payload;
  return line.dump();
}

EventLog::~EventLog() { flush(); }

void EventLog::write_jsonl(const std::string& path) {
  auto file = std::make_unique<std::ofstream>(path, std::ios::out | std::ios::trunc);
  if (!*file) throw Error("cannot open the event log '" + path + "' for writing");
  std::lock_guard lock(mutex_);
  jsonl_ = std::move(file);
}

void EventLog::write_transcript(std::ostream& out) {
  std::lock_guard lock(mutex_);
  transcript_ = &out;
}

void EventLog::keep_in_memory(bool keep) {
  std::lock_guard lock(mutex_);
  keep_ = keep;
}

void EventLog::add_listener(Listener listener) {
  std::lock_guard lock(mutex_);
  listeners_.push_back(std::move(listener));
}

std::string EventLog::transcript_line(const Event& event) {
  char time[32];
  std::snprintf(time, sizeof time, "[%9.3f]", event.t);
  std::string line = std::string(time) + " ";
  std::string source = event.source;
  if (source.size() < 16) source.resize(16, ' ');
  line += source + " " + event.type;
  if (event.payload.is_object()) {
    for (const auto& [key, value] : event.payload.items()) {
      line += " " + key + "=" + (value.is_string() ? value.get<std::string>() : value.dump());
    }
  } else if (!event.payload.is_null()) {
    line += " " + event.payload.dump();
  }
  return line;
}

void EventLog::publish(Event event) {
  std::lock_guard lock(mutex_);
  ++count_;
  if (jsonl_) {
    *jsonl_ << event.to_json_line() << '\n';
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush_ > std::chrono::milliseconds(500)) {
      jsonl_->flush();
      last_flush_ = now;
    }
  }
  if (transcript_) *transcript_ << transcript_line(event) << '\n';
  for (const auto& listener : listeners_) listener(event);
  if (keep_) kept_.push_back(std::move(event));
}

void EventLog::flush() {
  std::lock_guard lock(mutex_);
  if (jsonl_) jsonl_->flush();
  if (transcript_) transcript_->flush();
}

std::vector<Event> EventLog::events() const {
  std::lock_guard lock(mutex_);
  return kept_;
}

std::size_t EventLog::count() const {
  std::lock_guard lock(mutex_);
  return count_;
}

}  // namespace selfsim
