#include "host_sim/sim/pil.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace hqpctl::sim {
namespace {

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

bool find_pil_target(const std::string& name, PilTarget* out) {
  if (name == "qemu-m7") {
    *out = {name, "mps2-an500", HQPCTL_FW_CONTROL_M7, "QEMU mps2-an500, Cortex-M7, double"};
    return true;
  }
  if (name == "qemu-m4f") {
    *out = {name, "mps2-an386", HQPCTL_FW_CONTROL_M4F, "QEMU mps2-an386, Cortex-M4F, float"};
    return true;
  }
  return false;
}

std::vector<std::string> pil_target_names() { return {"qemu-m7", "qemu-m4f"}; }

// ---- SlcanStreamBus ----

hal::TxStatus SlcanStreamBus::send(const hal::CanFrame& frame) {
  char line[hal::kSlcanMaxLine];
  std::size_t n = 0;
  if (hal::slcan_encode(frame, line, sizeof(line), &n) != hal::SlcanEncodeStatus::kOk)
    return hal::TxStatus::kInvalidFrame;
  if (!write_all(fd_, line, n)) return hal::TxStatus::kLinkDown;
  ++counters_.tx_frames;
  return hal::TxStatus::kOk;
}

bool SlcanStreamBus::send_command(const char* command) {
  const std::string line = std::string(command) + hal::kSlcanEnd;
  return write_all(fd_, line.data(), line.size());
}

hal::RxStatus SlcanStreamBus::receive(hal::CanFrame& out, std::uint32_t timeout_us) {
  const std::int64_t deadline = now_ms() + static_cast<std::int64_t>(timeout_us / 1000u) + 1;
  for (;;) {
    while (pos_ < have_) {
      const hal::SlcanEvent e = decoder_.push(buf_[pos_++], out);
      if (e == hal::SlcanEvent::kFrame) {
        ++counters_.rx_frames;
        return hal::RxStatus::kOk;
      }
      // Command answers (CR, BEL) carry no frame; a malformed line is counted by the decoder.
    }
    if (eof_) return hal::RxStatus::kLinkDown;
    const std::int64_t left = deadline - now_ms();
    if (left <= 0) return hal::RxStatus::kTimeout;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return r == 0 ? hal::RxStatus::kTimeout : hal::RxStatus::kIoError;
    const ssize_t n = ::recv(fd_, buf_, sizeof(buf_), 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof_ = true;
      continue;
    }
    have_ = static_cast<std::size_t>(n);
    pos_ = 0;
  }
}

// ---- QemuController ----

QemuController::~QemuController() { kill_and_reap(); }

void QemuController::kill_and_reap() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  if (fd_ >= 0) ::close(fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  fd_ = listen_fd_ = -1;
  if (!socket_path_.empty()) ::unlink(socket_path_.c_str());
  socket_path_.clear();
  if (!log_path_.empty()) {  // keep what QEMU printed, then leave no temporary files
    output_ = output();
    ::unlink(log_path_.c_str());
    log_path_.clear();
  }
  if (!dir_.empty()) ::rmdir(dir_.c_str());
  dir_.clear();
}

bool QemuController::start(const PilOptions& o, std::string* error) {
  opt_ = o;
  const std::string image = o.image.empty() ? o.target.image : o.image;
  if (::access(image.c_str(), R_OK) != 0) {
    *error = "no image " + image + " (build fw_control with the preset cortex-" + o.target.name.substr(5) +
             ", or --image FILE)";
    return false;
  }
  char tmpl[] = "/tmp/hqp_sim_pil.XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) {
    *error = "cannot create a temporary folder";
    return false;
  }
  dir_ = tmpl;
  socket_path_ = dir_ + "/uart0.sock";
  log_path_ = dir_ + "/qemu.log";
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", socket_path_.c_str());
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 1) != 0) {
    *error = "cannot listen on " + socket_path_;
    return false;
  }
  const bool icount = !o.icount.empty() && o.icount != "off";
  const std::string append =
      std::string("mode=pil") + (icount ? " wfi=0" : "") + (o.extra_image_args.empty() ? "" : " " + o.extra_image_args);
  // QEMU connects to our socket (client chardev). The step never waits for the UART, so under
  // -icount its instruction count is the same as in the timed replay.
  std::vector<std::string> args = {o.qemu,
                                   "-M",
                                   o.target.machine,
                                   "-display",
                                   "none",
                                   "-monitor",
                                   "none",
                                   "-chardev",
                                   "socket,id=uart0,path=" + socket_path_,
                                   "-serial",
                                   "chardev:uart0",
                                   "-semihosting-config",
                                   "enable=on,target=native",
                                   "-kernel",
                                   image,
                                   "-append",
                                   append};
  if (icount) args.insert(args.end() - 4, {"-icount", o.icount});
  for (const std::string& a : args) command_ += (command_.empty() ? "" : " ") + a;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int log_fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  pid_ = ::fork();
  if (pid_ == 0) {
    // Child: only async-signal-safe calls. QEMU dies with hqp_sim (no orphan).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::dup2(null_fd, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  ::close(null_fd);
  if (pid_ < 0) {
    *error = "cannot start " + o.qemu;
    return false;
  }
  const std::int64_t deadline = now_ms() + o.start_timeout_ms;
  while (now_ms() < deadline) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      fd_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd_ >= 0) break;
    }
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      *error = "QEMU exited before connecting its UART (" + command_ + "):\n" + output();
      return false;
    }
  }
  if (fd_ < 0) {
    *error = "QEMU did not connect its UART within " + std::to_string(o.start_timeout_ms) + " ms";
    kill_and_reap();
    return false;
  }
  bus_ = std::make_unique<SlcanStreamBus>(fd_);
  return true;
}

bool QemuController::finish(std::uint32_t timeout_ms, int* exit_status, std::string* error) {
  *exit_status = -1;
  if (pid_ <= 0) {
    *error = "QEMU is not running";
    return false;
  }
  if (bus_) bus_->send_command("C");
  const std::int64_t deadline = now_ms() + timeout_ms;
  while (now_ms() < deadline) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      *exit_status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
      kill_and_reap();
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  *error = "QEMU did not exit within " + std::to_string(timeout_ms) + " ms of the close command (killed)";
  kill_and_reap();
  return false;
}

std::string QemuController::output() const {
  if (log_path_.empty()) return output_;
  std::ifstream f(log_path_);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace hqpctl::sim
