// A few preallocated messages per publisher (for any component): a message whose subscribers have all let go
// (use_count() == 1) is filled again, so the steady state allocates nothing per packet.
#pragma once

#include <array>
#include <cstddef>
#include <memory>

namespace exabot {

template <class Msg, std::size_t N = 4>
class MessagePool {
 public:
  MessagePool() {
    for (auto& m : items_) m = std::make_shared<Msg>();
  }
  // A message nobody else holds; when every pooled one is still in use (a slow subscriber),
  // a fresh one is allocated instead of overwriting a message someone may still read.
  std::shared_ptr<Msg> take() {
    for (std::size_t i = 0; i < N; ++i) {
      auto& m = items_[(next_ + i) % N];
      if (m.use_count() == 1) {
        next_ = (next_ + i + 1) % N;
        return m;
      }
    }
    return std::make_shared<Msg>();
  }

 private:
  std::array<std::shared_ptr<Msg>, N> items_;
  std::size_t next_ = 0;
};

}  // namespace exabot
