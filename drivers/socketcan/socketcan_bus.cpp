#include "drivers/socketcan/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

// The kernel's CMSG_*, NLMSG_* and RTA_* macros are C casts; nothing else here is.
#pragma GCC diagnostic ignored "-Wold-style-cast"

namespace gcmsc::can {

namespace {
constexpr int kMaxErrorFramesPerReceive = 16;  // bounds receive(): error frames are skipped
// EWOULDBLOCK == EAGAIN on Linux.
bool wouldBlock(int e) {
  return e == EAGAIN;
}
}  // namespace

SocketCanBus::~SocketCanBus() {
  close();
}

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) (void)::close(fd_);
  fd_ = -1;
}

OpenStatus SocketCanBus::open(const SocketCanConfig& cfg) noexcept {
  if (fd_ >= 0) return OpenStatus::kAlreadyOpen;
  if (cfg.ifname == nullptr) return OpenStatus::kBadName;
  const std::size_t name_len = std::strlen(cfg.ifname);
  if (name_len == 0 || name_len >= IFNAMSIZ) return OpenStatus::kBadName;
  if (cfg.n_filters < 0 || cfg.n_filters > kSocketCanMaxFilters ||
      (cfg.n_filters > 0 && cfg.filter_ids == nullptr)) {
    return OpenStatus::kFilterFailed;
  }
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return OpenStatus::kSocketFailed;
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, cfg.ifname, name_len + 1);
  if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    (void)::close(s);
    return OpenStatus::kNoSuchInterface;
  }
  const int ifindex = ifr.ifr_ifindex;
  if (cfg.fd) {
    // MTU check before switching FD on (can-utils cansend.c).
    if (::ioctl(s, SIOCGIFMTU, &ifr) < 0 || ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      (void)::close(s);
      return OpenStatus::kFdNotSupported;
    }
    const int on = 1;
    if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
      (void)::close(s);
      return OpenStatus::kFdNotSupported;
    }
  }
  // One exact-match filter per identifier; none given = accept all ({0, 0}, not an empty list:
  // an empty CAN_RAW_FILTER receives nothing).
  can_filter filters[kSocketCanMaxFilters];
  int n = 0;
  if (cfg.n_filters == 0 || cfg.filter_ids == nullptr) {
    filters[0].can_id = 0;
    filters[0].can_mask = 0;
    n = 1;
  } else {
    for (; n < cfg.n_filters; ++n) {
      filters[n].can_id = cfg.filter_ids[n] & CAN_SFF_MASK;
      filters[n].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                                  CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                  CAN_ERR_RESTARTED;
  const int on = 1;
  bool ok =
      ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   static_cast<socklen_t>(sizeof(can_filter) * static_cast<unsigned>(n))) == 0;
  ok = ok && ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) == 0;
  ok = ok && ::setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) == 0;
  ok = ok && ::setsockopt(s, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) == 0;
  if (cfg.recv_own_msgs)
    ok = ok && ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) == 0;
  if (cfg.rcvbuf_bytes > 0)
    ok = ok &&
         ::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &cfg.rcvbuf_bytes, sizeof cfg.rcvbuf_bytes) == 0;
  if (!ok) {
    (void)::close(s);
    return OpenStatus::kFilterFailed;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    (void)::close(s);
    return OpenStatus::kBindFailed;
  }
  fd_ = s;
  ifindex_ = ifindex;
  fd_enabled_ = cfg.fd;
  state_ = BusState::kErrorActive;
  kernel_drops_ = 0;
  return OpenStatus::kOk;
}

SendStatus SocketCanBus::send(const Frame& frame) noexcept {
  if (fd_ < 0) {
    ++counters_.io_errors;
    return SendStatus::kIoError;
  }
  if (state_ == BusState::kBusOff) {
    ++counters_.tx_rejected;
    return SendStatus::kBusOff;
  }
  if (!isWellFormed(frame)) {
    ++counters_.tx_rejected;
    return SendStatus::kBadFrame;
  }
  if (frame.isFd() && !fd_enabled_) {
    ++counters_.tx_rejected;
    return SendStatus::kFdDisabled;
  }
  canfd_frame out{};
  out.can_id = frame.id & CAN_SFF_MASK;
  out.len = frame.len;
  std::memcpy(out.data, frame.data, frame.len);
  std::size_t size = CAN_MTU;
  if (frame.isFd()) {
    size = CANFD_MTU;
    if ((frame.flags & kFlagBrs) != 0) out.flags = static_cast<std::uint8_t>(out.flags | CANFD_BRS);
  }
  const ssize_t w = ::write(fd_, &out, size);
  if (w == static_cast<ssize_t>(size)) {
    ++counters_.tx_frames;
    return SendStatus::kOk;
  }
  if (w < 0 && (wouldBlock(errno) || errno == ENOBUFS)) {
    ++counters_.tx_queue_full;
    return SendStatus::kQueueFull;
  }
  if (w < 0 && errno == ENETDOWN) {
    ++counters_.tx_rejected;
    return SendStatus::kBusOff;
  }
  ++counters_.io_errors;
  return SendStatus::kIoError;
}

void SocketCanBus::onErrorFrame(std::uint32_t can_id, const std::uint8_t* data) noexcept {
  ++counters_.error_frames;
  last_err_class_ = can_id & CAN_ERR_MASK;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    if (state_ != BusState::kBusOff) ++counters_.bus_off_events;
    state_ = BusState::kBusOff;
    return;
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0) {
    state_ = BusState::kErrorActive;
    return;
  }
  if ((can_id & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = data[1];
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      state_ = BusState::kErrorPassive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      state_ = BusState::kErrorWarning;
    } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0) {
      state_ = BusState::kErrorActive;
    }
    if ((c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) ++counters_.rx_overflow;
  }
}

RecvStatus SocketCanBus::receive(Frame& frame) noexcept {
  if (fd_ < 0) {
    ++counters_.io_errors;
    return RecvStatus::kIoError;
  }
  for (int n = 0; n < kMaxErrorFramesPerReceive; ++n) {
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl;
    msg.msg_controllen = sizeof ctrl;
    const ssize_t r = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (r < 0) {
      if (wouldBlock(errno)) return RecvStatus::kNoFrame;
      ++counters_.io_errors;
      return RecvStatus::kIoError;
    }
    std::int64_t t_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        t_ns = static_cast<std::int64_t>(tv.tv_sec) * 1000000000 +
               static_cast<std::int64_t>(tv.tv_usec) * 1000;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        counters_.rx_overflow += drops - kernel_drops_;  // the kernel's count is cumulative
        kernel_drops_ = drops;
      }
    }
    if (r != static_cast<ssize_t>(CAN_MTU) && r != static_cast<ssize_t>(CANFD_MTU)) {
      ++counters_.io_errors;
      return RecvStatus::kIoError;
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      onErrorFrame(in.can_id, in.data);
      continue;
    }
    if ((in.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {
      ++counters_.rx_frames;  // counted, but this protocol has no extended or remote frames:
      frame = Frame{};        // deliver with an impossible id so the master counts it unknown
      frame.id = 0xFFFFFFFFu;
      frame.timestamp_ns = t_ns;
      return RecvStatus::kFrame;
    }
    Frame f;
    f.id = in.can_id & CAN_SFF_MASK;
    const bool is_fd = r == static_cast<ssize_t>(CANFD_MTU);
    f.len = in.len > (is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)
                ? static_cast<std::uint8_t>(is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)
                : in.len;
    if (is_fd) {
      f.flags = kFlagFd;
      if ((in.flags & CANFD_BRS) != 0) f.flags = static_cast<std::uint8_t>(f.flags | kFlagBrs);
      if ((in.flags & CANFD_ESI) != 0) f.flags = static_cast<std::uint8_t>(f.flags | kFlagEsi);
    }
    std::memcpy(f.data, in.data, f.len);
    f.timestamp_ns = t_ns;
    frame = f;
    ++counters_.rx_frames;
    return RecvStatus::kFrame;
  }
  return RecvStatus::kNoFrame;
}

bool SocketCanBus::waitReadable(const SocketCanBus* const* buses, int n, int timeout_ms) noexcept {
  if (buses == nullptr || n < 1 || n > kSocketCanMaxWait) return false;
  pollfd fds[kSocketCanMaxWait] = {};
  for (int i = 0; i < n; ++i) {
    fds[i].fd = buses[i] != nullptr ? buses[i]->fd_ : -1;  // poll(2) skips a negative fd
    fds[i].events = POLLIN;
  }
  return ::poll(fds, static_cast<nfds_t>(n), timeout_ms) > 0;
}

RestartStatus SocketCanBus::restart() noexcept {
  if (state_ != BusState::kBusOff) return RestartStatus::kNotBusOff;
  // RTM_NEWLINK { ifinfomsg, IFLA_LINKINFO { IFLA_INFO_KIND "can", IFLA_INFO_DATA {
  // IFLA_CAN_RESTART 1 } } }
  struct {
    nlmsghdr nh;
    ifinfomsg ifi;
    char attrs[64];
  } req{};
  req.nh.nlmsg_type = RTM_NEWLINK;
  req.nh.nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK;
  req.ifi.ifi_family = AF_UNSPEC;
  req.ifi.ifi_index = ifindex_;
  char* p = req.attrs;
  auto put = [&p](unsigned short type, const void* data, unsigned short len) -> rtattr* {
    auto* a = reinterpret_cast<rtattr*>(p);
    a->rta_type = type;
    a->rta_len = static_cast<unsigned short>(RTA_LENGTH(len));
    if (len > 0) std::memcpy(RTA_DATA(a), data, len);
    p += RTA_ALIGN(a->rta_len);
    return a;
  };
  rtattr* linkinfo = put(IFLA_LINKINFO, nullptr, 0);
  put(IFLA_INFO_KIND, "can", 3);
  rtattr* info_data = put(IFLA_INFO_DATA, nullptr, 0);
  const std::uint32_t one = 1;
  put(IFLA_CAN_RESTART, &one, sizeof one);
  info_data->rta_len = static_cast<unsigned short>(p - reinterpret_cast<char*>(info_data));
  linkinfo->rta_len = static_cast<unsigned short>(p - reinterpret_cast<char*>(linkinfo));
  req.nh.nlmsg_len = static_cast<std::uint32_t>(NLMSG_LENGTH(sizeof(ifinfomsg)) +
                                                static_cast<std::size_t>(p - req.attrs));
  const int nl = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (nl < 0) return RestartStatus::kFailed;
  bool ok = ::send(nl, &req, req.nh.nlmsg_len, 0) == static_cast<ssize_t>(req.nh.nlmsg_len);
  if (ok) {
    char buf[256];
    const ssize_t r = ::recv(nl, buf, sizeof buf, 0);
    ok = false;
    if (r >= static_cast<ssize_t>(NLMSG_LENGTH(sizeof(nlmsgerr)))) {
      const auto* h = reinterpret_cast<const nlmsghdr*>(buf);
      if (h->nlmsg_type == NLMSG_ERROR)
        ok = reinterpret_cast<const nlmsgerr*>(NLMSG_DATA(h))->error == 0;
    }
  }
  (void)::close(nl);
  if (!ok) return RestartStatus::kFailed;
  ++counters_.restarts;
  state_ = BusState::kErrorActive;
  return RestartStatus::kOk;
}

}  // namespace gcmsc::can
