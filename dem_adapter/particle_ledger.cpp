#include "particle_ledger.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_set>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::dem {
namespace {
using protocol::fields::ParticleState;
constexpr const char* kAxis[3] = {"x", "y", "z"};
constexpr std::size_t kShown = 3;  // lost particles described one by one in a message
}  // namespace

ParticleLedger::Last ParticleLedger::last_of(const double* r) {
  return Last{{r[ParticleState::x], r[ParticleState::y], r[ParticleState::z]},
              {r[ParticleState::vx], r[ParticleState::vy], r[ParticleState::vz]}};
}

void ParticleLedger::start(const StateRows& state) {
  last_.clear();
  for (std::size_t i = 0; i < state.rows; ++i) {
    const double* r = state.row(i);
    last_[static_cast<int>(r[ParticleState::tag])] = last_of(r);
  }
  at_start_ = now_ = last_.size();
}

void ParticleLedger::removed_on_request(const std::vector<int>& tags) {
  removed_this_window_.insert(removed_this_window_.end(), tags.begin(), tags.end());
}

void ParticleLedger::update(const StateRows& state, std::uint64_t sync_point, double time) {
  std::unordered_map<int, Last> now;
  now.reserve(state.rows);
  for (std::size_t i = 0; i < state.rows; ++i) {
    const double* r = state.row(i);
    const int tag = static_cast<int>(r[ParticleState::tag]);
    now[tag] = last_of(r);
    if (!last_.count(tag)) ++inserted_;
  }
  const std::unordered_set<int> requested(removed_this_window_.begin(), removed_this_window_.end());
  removed_this_window_.clear();
  std::vector<std::pair<int, Last>> gone;
  for (const auto& [tag, last] : last_) {
    if (now.count(tag)) continue;
    if (requested.count(tag))
      ++removed_;
    else
      gone.emplace_back(tag, last);
  }
  last_.swap(now);
  now_ = last_.size();
  if (gone.empty()) return;
  std::sort(gone.begin(), gone.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (lost_ == 0) {
    first_loss_window_ = sync_point;
    first_lost_tag_ = gone.front().first;
  }
  lost_ += gone.size();
  ++windows_with_losses_;
  const std::string what = describe_lost(gone, sync_point, time);
  if (policy_ == LostParticles::stop)
    throw UserError(fmt::format(
        "participant '{}': {}. The run stops: a particle the DEM drops silently makes the rest of the run wrong "
        "without a sign. If particles may leave this case, add `--lost-particles warn` to the args of participant "
        "'{}' in the case file (the run then counts them in its summary), or close the box in {} with a wall or a "
        "periodic boundary",
        context_.participant, what, context_.participant, context_.script));
  std::printf("pfc-liggghts '%s': WARNING: %s; %llu lost so far (--lost-particles warn)\n",
              context_.participant.c_str(), what.c_str(), static_cast<unsigned long long>(lost_));
  std::fflush(stdout);
}

// "LIGGGHTS lost particle tag 7 in window 3 (...): last seen ... ; it most likely left ..."
std::string ParticleLedger::describe_lost(const std::vector<std::pair<int, Last>>& gone, std::uint64_t sync_point,
                                          double time) const {
  const auto& box = context_.box;
  std::string text = fmt::format(
      "LIGGGHTS lost {} {} in window {} (t = {:.9g} to {:.9g} s) that {} not removed on request "
      "(particle_removals)",
      gone.size() == 1 ? "particle" : fmt::format("{} particles:", gone.size()),
      gone.size() == 1 ? fmt::format("tag {}", gone.front().first) : std::string("tags"), sync_point, time,
      time + context_.window, gone.size() == 1 ? "was" : "were");
  if (gone.size() > 1) {
    std::string tags;
    for (std::size_t i = 0; i < std::min<std::size_t>(gone.size(), 20); ++i)
      tags += fmt::format("{}{}", i ? ", " : " ", gone[i].first);
    if (gone.size() > 20) tags += fmt::format(" and {} more", gone.size() - 20);
    text.insert(text.find("tags") + 4, tags);
  }
  for (std::size_t i = 0; i < std::min(gone.size(), kShown); ++i) {
    const auto& [tag, last] = gone[i];
    const double speed = std::sqrt(last.v[0] * last.v[0] + last.v[1] * last.v[1] + last.v[2] * last.v[2]);
    text += fmt::format(
        "; tag {} was last seen at the start of the window at x, y, z = {:.6g}, {:.6g}, {:.6g} m "
        "moving at v = {:.6g}, {:.6g}, {:.6g} m/s (speed {:.6g} m/s)",
        tag, last.x[0], last.x[1], last.x[2], last.v[0], last.v[1], last.v[2], speed);
    // Where it was heading: the first non-periodic face its straight path crosses.
    double exit_time = std::numeric_limits<double>::infinity();
    int exit_axis = -1;
    bool exit_high = false;
    for (int d = 0; d < 3; ++d) {
      if (box.periodic[d] || last.v[d] == 0) continue;
      const double face = last.v[d] > 0 ? box.hi[d] : box.lo[d];
      const double t = (face - last.x[d]) / last.v[d];
      if (t >= 0 && t < exit_time) {
        exit_time = t;
        exit_axis = d;
        exit_high = last.v[d] > 0;
      }
    }
    if (exit_axis >= 0 && exit_time <= 2 * context_.window)
      text += fmt::format(
          ", which takes it through the box's {}-{} face ({} = {:.6g} m) {:.3g} s later: LIGGGHTS "
          "deletes particles that cross a non-periodic boundary",
          kAxis[exit_axis], exit_high ? "high" : "low", kAxis[exit_axis],
          exit_high ? box.hi[exit_axis] : box.lo[exit_axis], exit_time);
    else
      text +=
          ", not toward a face of the box within the window (deleted by a fix or command of the script, or "
          "accelerated out of the box within the window)";
  }
  if (gone.size() > kShown) text += fmt::format("; and {} more", gone.size() - kShown);
  text += fmt::format(
      ". The DEM box is [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] m. A particle thrown "
      "out of the box usually means an unstable coupling (e.g. explicit drag with a window above "
      "twice the particle relaxation time) or a wrong initial velocity or insertion",
      box.lo[0], box.hi[0], box.lo[1], box.hi[1], box.lo[2], box.hi[2]);
  return text;
}

void ParticleLedger::add_to(protocol::EndReport& report) const {
  report.counters.emplace_back("particles at the start", static_cast<double>(at_start_));
  report.counters.emplace_back("inserted", static_cast<double>(inserted_));
  report.counters.emplace_back("removed on request", static_cast<double>(removed_));
  report.counters.emplace_back("lost", static_cast<double>(lost_));
  report.counters.emplace_back("at the end", static_cast<double>(now_));
  if (lost_ > 0)
    report.warnings.push_back(
        fmt::format("LIGGGHTS lost {} particle(s) in {} window(s), the first in window {} (tag "
                    "{}); --lost-particles warn let the run go on (see this participant's log)",
                    lost_, windows_with_losses_, first_loss_window_, first_lost_tag_));
}

}  // namespace pfc::dem
