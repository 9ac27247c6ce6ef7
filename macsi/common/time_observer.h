#pragma once
/// Lets a composition root watch while an actor (a robot action, a caregiver behaviour) makes
/// simulated time pass: the actor calls Tick() as it advances, and the observer's callback runs
/// every period_s of simulated time (e.g. to render a frame and run perception at a reduced rate
/// during actions).

#include <functional>

namespace macsi {

class TimeObserver {
 public:
  TimeObserver() = default;
  TimeObserver(double period_s, std::function<void(double time_s)> callback)
      : period_s_(period_s), callback_(std::move(callback)) {}

  /// Call after advancing time to time_s (seconds); runs the callback when a period has passed.
  void Tick(double time_s) {
    if (!callback_) return;
    if (time_s + 1e-9 >= next_s_) {
      callback_(time_s);
      next_s_ = time_s + period_s_;
    }
  }
  bool active() const { return static_cast<bool>(callback_); }
  double period_s() const { return period_s_; }

 private:
  double period_s_ = 0.1;
  double next_s_ = 0;
  std::function<void(double)> callback_;
};

}  // namespace macsi
