#pragma once
// ConcurrencyLimit: at most `limit` holders at once, without waiting. A call that finds the
// limit reached is refused at once (the caller answers RESOURCE_EXHAUSTED with a retry delay),
// so that work which serializes on a shared resource — Render's one offscreen GL context — can
// never pile up on the worker pool and starve the other requests.

#include <atomic>
#include <cstddef>
#include <optional>

namespace frogger::server {

class ConcurrencyLimit {
 public:
  /// RAII: held while alive; moving transfers it.
  class Permit {
   public:
    Permit(Permit&& other) noexcept : owner_(other.owner_) { other.owner_ = nullptr; }
    Permit& operator=(Permit&&) = delete;
    Permit(const Permit&) = delete;
    Permit& operator=(const Permit&) = delete;
    ~Permit() {
      if (owner_ != nullptr) owner_->in_flight_.fetch_sub(1);
    }

   private:
    friend class ConcurrencyLimit;
    explicit Permit(ConcurrencyLimit* owner) : owner_(owner) {}
    ConcurrencyLimit* owner_;
  };

  /// `limit` ≥ 1 (validated by the caller's configuration).
  explicit ConcurrencyLimit(std::size_t limit) : limit_(limit) {}

  /// A permit, or nothing when `limit` holders already have one.
  std::optional<Permit> try_acquire() {
    std::size_t current = in_flight_.load();
    while (current < limit_) {
      if (in_flight_.compare_exchange_weak(current, current + 1)) return Permit(this);
    }
    return std::nullopt;
  }

  std::size_t in_flight() const { return in_flight_.load(); }
  std::size_t limit() const { return limit_; }

 private:
  const std::size_t limit_;
  std::atomic<std::size_t> in_flight_{0};
};

}  // namespace frogger::server
