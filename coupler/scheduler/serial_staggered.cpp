// Serial staggered (Gauss-Seidel) coupling: within a window the participants
// advance one after another in scheme.order; each starts from the newest value
// of every field it needs: produced earlier in the same window by a participant
// before it, or in the previous window by one after it (none in window 0).
#include <map>

#include "pfc/scheduler/coupling_scheme.hpp"

namespace pfc::scheduler {
namespace {

class SerialStaggered final : public CouplingScheme {
 public:
  explicit SerialStaggered(const CaseConfig& config) : config_(config) {
    for (const auto& name : config.scheme.order) order_.push_back(config.participant_index(name));
    if (order_.empty())
      for (int i = 0; i < static_cast<int>(config.participants.size()); ++i) order_.push_back(i);
    for (std::size_t pos = 0; pos < order_.size(); ++pos) position_[order_[pos]] = static_cast<int>(pos);
  }

  std::string name() const override { return "serial_staggered"; }

  SyncPoint sync_point(std::uint64_t k) const override {
    SyncPoint sp;
    sp.index = k;
    sp.time = static_cast<double>(k) * config_.window;
    for (int p : order_) {
      const auto& participant = config_.participants[p];
      Step step;
      step.participant = p;
      for (const auto& need : participant.needs) {
        const FieldConfig* field = config_.find_field(need);
        const int producer = config_.participant_index(field->producer);
        const bool earlier = position_.at(producer) < position_.at(p);
        const std::int64_t window = earlier ? static_cast<std::int64_t>(k) : static_cast<std::int64_t>(k) - 1;
        step.inputs.push_back({field->id, window});
      }
      for (const auto& offer : participant.offers) {
        const FieldConfig* field = config_.find_field(offer);
        Delivery d{field->id, p, {}};
        for (const auto& consumer : field->consumers) d.to.push_back(config_.participant_index(consumer));
        step.outputs.push_back(d);
      }
      sp.steps.push_back(step);
    }
    return sp;
  }

 private:
  const CaseConfig& config_;
  std::vector<int> order_;
  std::map<int, int> position_;
};

}  // namespace

std::unique_ptr<CouplingScheme> make_serial_staggered(const CaseConfig& config) {
  return std::make_unique<SerialStaggered>(config);
}

}  // namespace pfc::scheduler
