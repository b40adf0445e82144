#include "fmp/platform/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fmp::platform {

namespace {
constexpr std::size_t kMaxFilters = 64;

int clamp_timeout(int ms) noexcept { return ms < 0 ? 0 : (ms > 60000 ? 60000 : ms); }

// poll() for `events` with a bounded timeout, retried on EINTR with the remaining time.
// Returns >0 ready, 0 timeout, <0 error (errno set).
int wait_fd(int fd, short events, int timeout_ms) noexcept {
  const std::uint64_t deadline = SocketCan::monotonic_us() + static_cast<std::uint64_t>(timeout_ms) * 1000u;
  for (;;) {
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r >= 0) return r;
    if (errno != EINTR) return -1;
    const std::uint64_t now = SocketCan::monotonic_us();
    if (now >= deadline) return 0;
    timeout_ms = static_cast<int>((deadline - now + 999u) / 1000u);
  }
}
}  // namespace

SocketCan::~SocketCan() { close(); }

SocketCan::SocketCan(SocketCan&& o) noexcept : fd_(o.fd_), errno_(o.errno_), dropped_(o.dropped_) {
  o.fd_ = -1;
}
SocketCan& SocketCan::operator=(SocketCan&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    errno_ = o.errno_;
    dropped_ = o.dropped_;
    o.fd_ = -1;
  }
  return *this;
}

void SocketCan::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::uint64_t SocketCan::monotonic_us() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}
std::uint64_t SocketCan::realtime_us() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

CanIoStatus SocketCan::open(const char* ifname, const SocketCanOptions& opt) noexcept {
  close();
  errno_ = 0;
  dropped_ = 0;
  if (ifname == nullptr || std::strlen(ifname) == 0 || std::strlen(ifname) >= IFNAMSIZ) {
    errno_ = EINVAL;
    return CanIoStatus::no_such_interface;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    errno_ = errno;
    return CanIoStatus::socket_error;
  }
  auto fail = [&](CanIoStatus s) {
    errno_ = errno;
    ::close(fd);
    return s;
  };
  const unsigned idx = ::if_nametoindex(ifname);
  if (idx == 0) return fail(CanIoStatus::no_such_interface);

  const int one = 1, zero = 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, opt.loopback ? &one : &zero, sizeof(int)) < 0)
    return fail(CanIoStatus::socket_error);
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, opt.receive_own_messages ? &one : &zero,
                   sizeof(int)) < 0)
    return fail(CanIoStatus::socket_error);
  const can_err_mask_t err_mask = opt.error_frames ? CAN_ERR_MASK : 0u;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0)
    return fail(CanIoStatus::socket_error);
  if (opt.filter_ids != nullptr && opt.filter_count > 0) {
    can_filter filters[kMaxFilters];
    const std::size_t n = opt.filter_count < kMaxFilters ? opt.filter_count : kMaxFilters;
    for (std::size_t i = 0; i < n; ++i) {
      filters[i].can_id = opt.filter_ids[i] & CAN_SFF_MASK;
      filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                     static_cast<socklen_t>(n * sizeof(can_filter))) < 0)
      return fail(CanIoStatus::socket_error);
  }
  // Reception timestamps and the kernel's drop counter ride along as control messages.
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof(one)) < 0)
    return fail(CanIoStatus::socket_error);
  (void)::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one));  // optional
  if (opt.rcvbuf_bytes > 0)
    (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &opt.rcvbuf_bytes, sizeof(int));
  if (opt.sndbuf_bytes > 0)
    (void)::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &opt.sndbuf_bytes, sizeof(int));

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0)
    return fail(CanIoStatus::bind_error);
  fd_ = fd;
  return CanIoStatus::ok;
}

CanIoStatus SocketCan::send(const can::Frame& f, int timeout_ms) noexcept {
  if (fd_ < 0) return CanIoStatus::not_open;
  if (f.dlc > can::kMaxDlc || (f.extended ? f.id > can::kExtendedIdMask : f.id > can::kStandardIdMask))
    return CanIoStatus::bad_frame;
  can_frame cf{};
  cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.remote ? CAN_RTR_FLAG : 0u);
  cf.can_dlc = f.dlc;
  std::memcpy(cf.data, f.data, f.dlc);
  timeout_ms = clamp_timeout(timeout_ms);
  const std::uint64_t deadline = monotonic_us() + static_cast<std::uint64_t>(timeout_ms) * 1000u;
  for (;;) {
    const ssize_t n = ::write(fd_, &cf, sizeof(cf));
    if (n == static_cast<ssize_t>(sizeof(cf))) return CanIoStatus::ok;
    if (n >= 0) {
      errno_ = EIO;
      return CanIoStatus::send_error;
    }
    errno_ = errno;
    if (errno_ == EINTR) continue;
    if (errno_ == ENETDOWN) return CanIoStatus::interface_down;
    if (errno_ != EAGAIN && errno_ != EWOULDBLOCK && errno_ != ENOBUFS) return CanIoStatus::send_error;
    // Queue full. CAN sockets report ENOBUFS without ever becoming unwritable, so waiting for
    // POLLOUT alone would spin: sleep briefly instead, until the deadline.
    const std::uint64_t now = monotonic_us();
    if (now >= deadline) return CanIoStatus::timeout;
    const std::uint64_t left = deadline - now;
    if (errno_ == ENOBUFS) {
      timespec ts{0, static_cast<long>((left < 200u ? left : 200u) * 1000u)};
      ::nanosleep(&ts, nullptr);
    } else if (wait_fd(fd_, POLLOUT, static_cast<int>((left + 999u) / 1000u)) < 0) {
      errno_ = errno;
      return CanIoStatus::send_error;
    }
  }
}

CanIoStatus SocketCan::receive(can::Frame& f, RxMeta& meta, int timeout_ms) noexcept {
  if (fd_ < 0) return CanIoStatus::not_open;
  timeout_ms = clamp_timeout(timeout_ms);
  for (;;) {
    can_frame cf{};
    iovec iov{&cf, sizeof(cf)};
    alignas(cmsghdr) unsigned char ctrl[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl;
    msg.msg_controllen = sizeof(ctrl);
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      errno_ = errno;
      if (errno_ == EINTR) continue;
      // Reported once per down transition; the socket stays bound to the interface.
      if (errno_ == ENETDOWN) return CanIoStatus::interface_down;
      if (errno_ != EAGAIN && errno_ != EWOULDBLOCK) return CanIoStatus::receive_error;
      if (timeout_ms == 0) return CanIoStatus::timeout;
      const int r = wait_fd(fd_, POLLIN, timeout_ms);
      if (r < 0) {
        errno_ = errno;
        return CanIoStatus::receive_error;
      }
      if (r == 0) return CanIoStatus::timeout;
      timeout_ms = 0;  // data is ready: one more non-blocking read, no second wait
      continue;
    }
    meta = RxMeta{};
    meta.mono_time_us = monotonic_us();
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
        meta.kernel_time_us = static_cast<std::uint64_t>(tv.tv_sec) * 1000000u +
                              static_cast<std::uint64_t>(tv.tv_usec);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t d = 0;
        std::memcpy(&d, CMSG_DATA(c), sizeof(d));
        dropped_ = d;
      }
    }
    meta.dropped_total = dropped_;
    if (n != static_cast<ssize_t>(sizeof(cf))) return CanIoStatus::unsupported_frame;
    f = can::Frame{};
    f.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
    f.remote = (cf.can_id & CAN_RTR_FLAG) != 0;
    f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    f.dlc = cf.can_dlc > can::kMaxDlc ? can::kMaxDlc : cf.can_dlc;
    std::memcpy(f.data, cf.data, f.dlc);
    if (cf.can_id & CAN_ERR_FLAG) {
      meta.error_class = cf.can_id & CAN_ERR_MASK;
      f.id = cf.can_id & CAN_ERR_MASK;
      return CanIoStatus::bus_error;
    }
    return CanIoStatus::ok;
  }
}

}  // namespace fmp::platform
