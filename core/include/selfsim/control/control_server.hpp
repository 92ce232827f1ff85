// The control interface of a running system: a line protocol on a Unix-domain socket
// (`selfsim run CONFIG --control PATH`) or on stdin (`--control -`). One command per
// line, one reply line per command, starting with "ok" or "error":
//
//   load PLUGIN          load a plugin (a name found in the search path, or a .so path)
//   add {YAML FLOW MAP}  add a component, e.g. add {name: b, type: actions.buttons, params: {}}
//   status               tick count, run time, component count
//   stop                 finish the current tick, stop components, exit
//   help                 the list of commands
//
// Commands run on the server's own thread, never on the tick thread.
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "selfsim/runtime/runtime.hpp"

namespace selfsim {

class ControlServer {
 public:
  explicit ControlServer(Runtime& runtime) : runtime_(runtime) {}
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  ~ControlServer();

  // Listens on a Unix-domain socket at `path` (replacing a stale socket file). Throws selfsim::Error.
  void listen(const std::string& path);
  // Reads commands from stdin on the server's thread until stdin closes or the server is
  // destroyed (the thread polls stdin with a short timeout; the destructor joins it).
  // Replies go to stdout. Throws selfsim::Error if the server already reads stdin.
  void read_stdin();

  // Runs one command line and returns its reply line (without the newline).
  [[nodiscard]] std::string execute(const std::string& line);

 private:
  void serve_socket();
  void serve_connection(int fd);
  void serve_stdin();

  Runtime& runtime_;
  std::atomic<bool> running_{false};
  int listen_fd_ = -1;
  std::string socket_path_;
  std::thread socket_thread_;
  std::atomic<bool> reading_stdin_{false};
  std::thread stdin_thread_;
};

}  // namespace selfsim
