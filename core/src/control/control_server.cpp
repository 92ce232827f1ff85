#include "selfsim/control/control_server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "selfsim/log.hpp"

namespace selfsim {

ControlServer::~ControlServer() {
  running_.store(false);
  reading_stdin_.store(false);
  if (socket_thread_.joinable()) socket_thread_.join();
  if (stdin_thread_.joinable()) stdin_thread_.join();
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(socket_path_.c_str());
  }
}

void ControlServer::listen(const std::string& path) {
  sockaddr_un address{};
  if (path.size() >= sizeof(address.sun_path)) {
    throw Error("control socket path '" + path + "' is too long (at most " +
                std::to_string(sizeof(address.sun_path) - 1) + " characters)");
  }
  int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw Error("cannot create the control socket: " + std::string(std::strerror(errno)));
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
  ::unlink(path.c_str());
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 || ::listen(fd, 4) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw Error("cannot listen on control socket '" + path + "': " + why);
  }
  listen_fd_ = fd;
  socket_path_ = path;
  running_.store(true);
  socket_thread_ = std::thread([this] { serve_socket(); });
  log().info("control interface listening on {}", path);
}

void ControlServer::serve_socket() {
  while (running_.load()) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    int client = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    serve_connection(client);
    ::close(client);
  }
}

void ControlServer::serve_connection(int fd) {
  std::string buffer;
  char chunk[4096];
  while (running_.load()) {
    pollfd p{fd, POLLIN, 0};
    int ready = ::poll(&p, 1, 100);
    if (ready < 0) return;
    if (ready == 0) continue;
    ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n <= 0) return;
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t newline;
    while ((newline = buffer.find('\n')) != std::string::npos) {
      std::string reply = execute(buffer.substr(0, newline)) + "\n";
      buffer.erase(0, newline + 1);
      if (::write(fd, reply.data(), reply.size()) < 0) return;
    }
    if (buffer.size() > (1u << 20)) return;  // a line longer than 1 MiB is not a command
  }
}

void ControlServer::read_stdin() {
  if (stdin_thread_.joinable()) throw Error("the control interface already reads stdin");
  reading_stdin_.store(true);
  stdin_thread_ = std::thread([this] { serve_stdin(); });
}

void ControlServer::serve_stdin() {
  // stdin is read with read(2) after a poll with a timeout, never with a blocking
  // std::getline: the destructor clears reading_stdin_ and joins this thread, which then
  // ends within one timeout whether or not a line ever comes.
  std::string buffer;
  char chunk[4096];
  while (reading_stdin_.load()) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (ready == 0) continue;
    const ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;  // stdin closed (or failed): no more commands
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t newline;
    while ((newline = buffer.find('\n')) != std::string::npos) {
      std::cout << execute(buffer.substr(0, newline)) << std::endl;
      buffer.erase(0, newline + 1);
    }
    if (buffer.size() > (1u << 20)) {  // a line longer than 1 MiB is not a command
      std::cout << "error a control line longer than 1 MiB is not a command; stopped reading stdin" << std::endl;
      return;
    }
  }
  // A last line without a newline, as std::getline would have read it.
  if (!buffer.empty() && reading_stdin_.load()) std::cout << execute(buffer) << std::endl;
}

std::string ControlServer::execute(const std::string& line_in) {
  std::string line = line_in;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  const auto space = line.find(' ');
  const std::string command = line.substr(0, space);
  std::string argument = space == std::string::npos ? "" : line.substr(space + 1);
  try {
    if (command.empty()) return "error empty command; try 'help'";
    if (command == "help") return "ok commands: load PLUGIN | add {YAML FLOW MAP} | status | stop | help";
    if (command == "status") {
      return "ok tick=" + std::to_string(runtime_.scheduler().ticks()) +
             " t=" + std::to_string(runtime_.scheduler().now()) +
             " types=" + std::to_string(runtime_.registry().size());
    }
    if (command == "stop") {
      runtime_.request_stop();
      return "ok stopping";
    }
    if (command == "load") {
      if (argument.empty()) return "error 'load' needs a plugin name or path";
      PluginInfo info = runtime_.hot_load(argument);
      std::string types;
      for (const auto& t : info.types) types += " " + t;
      return "ok loaded " + info.name + " " + info.version + types;
    }
    if (command == "add") {
      if (argument.empty()) return "error 'add' needs a component, e.g. add {name: x, type: sensor.y}";
      ComponentConfig component = parse_component(argument, "control");
      runtime_.hot_add(component);
      return "ok added " + component.name;
    }
    return "error unknown command '" + command + "'; try 'help'";
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (auto& ch : what) {
      if (ch == '\n') ch = ';';
    }
    return "error " + what;
  }
}

}  // namespace selfsim
