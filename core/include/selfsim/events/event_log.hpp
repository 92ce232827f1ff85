// The run's event log: fans every published event out to its outputs (a JSONL file,
// the readable transcript on stdout, an in-memory list for tests). Thread-safe, so a
// loader thread can report hot-added plugins; events keep their publication order.
// The JSONL file is flushed at least twice a second, so it can be followed while running.
#pragma once

#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <ostream>
#include <vector>

#include "selfsim/events/event.hpp"

namespace selfsim {

class EventLog final : public EventSink {
 public:
  using Listener = std::function<void(const Event&)>;

  EventLog() = default;
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;
  ~EventLog() override;

  // Writes one JSON object per line to `path`; throws selfsim::Error if it cannot be opened.
  void write_jsonl(const std::string& path);
  // Writes the readable transcript ("[   1.250] counter        threshold_crossed value=3").
  void write_transcript(std::ostream& out);
  // Keeps every event in memory (tests, `selfsim run` summaries).
  void keep_in_memory(bool keep = true);
  void add_listener(Listener listener);

  void publish(Event event) override;
  void flush();

  [[nodiscard]] std::vector<Event> events() const;
  [[nodiscard]] std::size_t count() const;

  // The transcript line of one event.
  [[nodiscard]] static std::string transcript_line(const Event& event);

 private:
  mutable std::mutex mutex_;
  std::unique_ptr<std::ofstream> jsonl_;
  std::chrono::steady_clock::time_point last_flush_{};
  std::ostream* transcript_ = nullptr;
  bool keep_ = false;
  std::vector<Event> kept_;
  std::vector<Listener> listeners_;
  std::size_t count_ = 0;
};

}  // namespace selfsim
