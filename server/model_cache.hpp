#pragma once
// ModelCache: a thread-safe, content-addressed cache of immutable models with
//   * single flight: concurrent requests for the same missing id build it once, the others wait
//     for that build (and see its exception if it fails; a failed build is not cached);
//   * LRU eviction of unpinned entries that are not in use while the budget is exceeded;
//   * pinned entries (the built-in models), never evicted and not counted against the budget;
//   * one budget for everything: the entries, reservations of builds in flight (reserve) and
//     memory derived from the entries elsewhere (charge: scenes, workspaces; see SceneCache).
// Values are shared immutable handles (e.g. std::shared_ptr<const RobotModel>). An entry whose
// value is in use (the `in_use` predicate: a request or a cached scene still holds it) is not
// evicted, because evicting it would free nothing; requests that cannot fit are refused
// instead (reserve/charge return false).

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <iterator>
#include <future>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace frogger::server {

template <typename Value>
class ModelCache {
 public:
  /// A built value and its estimated resident size.
  struct Built {
    Value value;
    std::size_t bytes = 0;
    /// A reservation (reserve) that the entry replaces: released as the entry is inserted, in
    /// the same step, so that the entry never has to evict itself to fit.
    std::size_t reserved = 0;
  };
  /// True when the value is still used outside the cache (it is then not evicted).
  using InUse = std::function<bool(const Value&)>;
  using Builder = std::function<Built()>;

  struct Lookup {
    Value value;
    bool built_now = false;  ///< false: found in the cache (or built by a concurrent caller)
  };

  struct Stats {
    std::size_t entries = 0;
    std::size_t pinned_entries = 0;
    std::size_t evictable_bytes = 0;
    std::size_t pinned_bytes = 0;
    std::size_t reserved_bytes = 0;  ///< builds in flight
    std::size_t charged_bytes = 0;   ///< derived memory charged from outside (charge())
    std::uint64_t hits = 0;
    std::uint64_t misses = 0;
    std::uint64_t evictions = 0;
  };

  /// An entry as listed by snapshot(), most recently used first among unpinned ones.
  struct Listing {
    std::string id;
    Value value;
    std::size_t bytes = 0;
    bool pinned = false;
  };

  explicit ModelCache(std::size_t budget_bytes, InUse in_use = {})
      : budget_bytes_(budget_bytes), in_use_(std::move(in_use)) {}

  std::size_t budget_bytes() const { return budget_bytes_; }

  /// The cached value for `id` (marking it most recently used), or nothing. Counts a hit or a
  /// miss.
  std::optional<Value> find(const std::string& id) {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(id);
    if (it == entries_.end()) {
      ++stats_.misses;
      return std::nullopt;
    }
    ++stats_.hits;
    touch(it->second);
    return it->second.value;
  }

  /// The value for `id`, built with `build` (outside the lock) when absent. Exceptions from
  /// `build` propagate to this caller and to every caller waiting on the same id.
  Lookup get_or_build(const std::string& id, const Builder& build) {
    std::shared_future<Value> pending;
    std::promise<Value> promise;
    {
      std::lock_guard lock(mutex_);
      if (auto it = entries_.find(id); it != entries_.end()) {
        ++stats_.hits;
        touch(it->second);
        return {it->second.value, false};
      }
      if (auto it = in_flight_.find(id); it != in_flight_.end()) {
        ++stats_.hits;  // served without building
        pending = it->second;
      } else {
        ++stats_.misses;
        in_flight_.emplace(id, promise.get_future().share());
      }
    }
    if (pending.valid()) return {pending.get(), false};

    try {
      Built built = build();
      {
        std::lock_guard lock(mutex_);
        reserved_bytes_ -= std::min(built.reserved, reserved_bytes_);
        insert_locked(id, built.value, built.bytes, /*pinned=*/false);
        in_flight_.erase(id);
      }
      promise.set_value(built.value);
      return {std::move(built.value), true};
    } catch (...) {
      {
        std::lock_guard lock(mutex_);
        in_flight_.erase(id);
      }
      promise.set_exception(std::current_exception());
      throw;
    }
  }

  /// Sets aside `bytes` of the budget for a model being built (a registration in flight),
  /// evicting least recently used entries not in use to make room. False (nothing reserved)
  /// when what cannot be evicted (reservations, charges, entries in use) leaves no room for
  /// it. Pair with release(), or hand it to the entry (Built::reserved).
  bool reserve(std::size_t bytes) {
    std::lock_guard lock(mutex_);
    if (!make_room_locked(bytes)) return false;
    reserved_bytes_ += bytes;
    return true;
  }

  void release(std::size_t bytes) {
    std::lock_guard lock(mutex_);
    reserved_bytes_ -= std::min(bytes, reserved_bytes_);
  }

  /// Charges `bytes` of memory derived from cached models (a scene, a workspace) to the budget,
  /// evicting as reserve() does. False (nothing charged) when it cannot fit. Pair with
  /// discharge() when that memory is freed.
  bool charge(std::size_t bytes) {
    std::lock_guard lock(mutex_);
    if (!make_room_locked(bytes)) return false;
    charged_bytes_ += bytes;
    return true;
  }

  void discharge(std::size_t bytes) {
    std::lock_guard lock(mutex_);
    charged_bytes_ -= std::min(bytes, charged_bytes_);
  }

  /// Everything counted against the budget now: unpinned entries, reservations and charges.
  std::size_t used_bytes() const {
    std::lock_guard lock(mutex_);
    return stats_.evictable_bytes + reserved_bytes_ + charged_bytes_;
  }

  /// Bytes reserved by registrations in flight.
  std::size_t reserved_bytes() const {
    std::lock_guard lock(mutex_);
    return reserved_bytes_;
  }

  /// Inserts (or replaces) a pinned entry: never evicted, outside the budget.
  void insert_pinned(const std::string& id, Value value, std::size_t bytes) {
    std::lock_guard lock(mutex_);
    insert_locked(id, std::move(value), bytes, /*pinned=*/true);
  }

  bool contains(const std::string& id) const {
    std::lock_guard lock(mutex_);
    return entries_.count(id) != 0;
  }

  /// All entries: pinned ones first (in insertion order), then unpinned ones from the most to
  /// the least recently used.
  std::vector<Listing> snapshot() const {
    std::lock_guard lock(mutex_);
    std::vector<Listing> listing;
    listing.reserve(entries_.size());
    for (const std::string& id : pinned_order_) {
      const Entry& entry = entries_.at(id);
      listing.push_back({id, entry.value, entry.bytes, true});
    }
    for (const std::string& id : lru_) {
      const Entry& entry = entries_.at(id);
      listing.push_back({id, entry.value, entry.bytes, false});
    }
    return listing;
  }

  Stats stats() const {
    std::lock_guard lock(mutex_);
    Stats stats = stats_;
    stats.reserved_bytes = reserved_bytes_;
    stats.charged_bytes = charged_bytes_;
    return stats;
  }

 private:
  struct Entry {
    Value value;
    std::size_t bytes = 0;
    bool pinned = false;
    typename std::list<std::string>::iterator lru_position;  ///< valid when !pinned
  };

  void touch(Entry& entry) {
    if (!entry.pinned) lru_.splice(lru_.begin(), lru_, entry.lru_position);
  }

  void erase_locked(typename std::unordered_map<std::string, Entry>::iterator it) {
    Entry& entry = it->second;
    if (entry.pinned) {
      stats_.pinned_bytes -= entry.bytes;
      --stats_.pinned_entries;
      std::erase(pinned_order_, it->first);
    } else {
      stats_.evictable_bytes -= entry.bytes;
      lru_.erase(entry.lru_position);
    }
    --stats_.entries;
    entries_.erase(it);
  }

  void insert_locked(const std::string& id, Value value, std::size_t bytes, bool pinned) {
    if (auto it = entries_.find(id); it != entries_.end()) erase_locked(it);
    Entry entry{std::move(value), bytes, pinned, {}};
    if (pinned) {
      pinned_order_.push_back(id);
      stats_.pinned_bytes += bytes;
      ++stats_.pinned_entries;
    } else {
      lru_.push_front(id);
      entry.lru_position = lru_.begin();
      stats_.evictable_bytes += bytes;
    }
    ++stats_.entries;
    entries_.emplace(id, std::move(entry));
    evict_over_budget_locked();
  }

  bool in_use_locked(const Entry& entry) const { return in_use_ && in_use_(entry.value); }

  // Whether `extra` more bytes fit once every entry not in use were evicted; if so, evicts
  // least recently used entries not in use until they do.
  bool make_room_locked(std::size_t extra) {
    std::size_t fixed = reserved_bytes_ + charged_bytes_;
    for (const std::string& id : lru_) {
      const Entry& entry = entries_.at(id);
      if (in_use_locked(entry)) fixed += entry.bytes;
    }
    if (extra > budget_bytes_ || fixed > budget_bytes_ - extra) return false;
    evict_over_budget_locked(extra);
    return true;
  }

  // Evicts from the least recently used end, skipping entries in use, until `extra` more bytes
  // fit (or nothing evictable is left). Reservations and charges count.
  void evict_over_budget_locked(std::size_t extra = 0) {
    const auto over = [&] {
      return stats_.evictable_bytes + reserved_bytes_ + charged_bytes_ + extra > budget_bytes_;
    };
    auto it = lru_.end();
    while (over() && it != lru_.begin()) {
      const auto victim = std::prev(it);
      const auto entry = entries_.find(*victim);
      if (in_use_locked(entry->second)) {
        it = victim;
        continue;
      }
      erase_locked(entry);  // `it` stays valid: only the victim's node goes
      ++stats_.evictions;
    }
  }

  const std::size_t budget_bytes_;
  const InUse in_use_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
  std::list<std::string> lru_;  ///< unpinned ids, most recently used first
  std::vector<std::string> pinned_order_;
  std::unordered_map<std::string, std::shared_future<Value>> in_flight_;
  std::size_t reserved_bytes_ = 0;
  std::size_t charged_bytes_ = 0;
  Stats stats_;
};

}  // namespace frogger::server
