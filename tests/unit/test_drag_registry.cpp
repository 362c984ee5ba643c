// The drag-law registry (fluid_adapter/models/src/drag_law_registry.cpp) and
// the input checks every law shares (DragLaw::ksl).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "pfc/core/user_error.hpp"
#include "pfc/models/drag_law.hpp"

namespace {

using pfc::UserError;
using pfc::models::drag_law_names;
using pfc::models::drag_laws;
using pfc::models::DragInput;
using pfc::models::DragLaw;
using pfc::models::DragLawInfo;
using pfc::models::make_drag_law;
using pfc::models::register_drag_law;
using ::testing::HasSubstr;

const std::vector<std::string> kBuiltIn{"stokes",       "schiller_naumann", "di_felice",
                                        "ergun_wen_yu", "beetstra",         "koch_hill"};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no pfc::UserError thrown";
  return "";
}

TEST(DragLawRegistry, ListsTheBuiltInLawsFirst) {
  const auto names = drag_law_names();
  ASSERT_GE(names.size(), kBuiltIn.size());
  for (std::size_t i = 0; i < kBuiltIn.size(); ++i) EXPECT_EQ(names[i], kBuiltIn[i]);
  for (const auto& info : drag_laws()) EXPECT_FALSE(info.summary.empty()) << info.name;
}

TEST(DragLawRegistry, EveryNameMakesTheLawOfThatName) {
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    ASSERT_NE(law, nullptr);
    EXPECT_EQ(law->name(), name);
  }
}

TEST(DragLawRegistry, UnknownNameListsTheKnownOnes) {
  const std::string message = message_of([] { make_drag_law("wen_yu"); });
  EXPECT_THAT(message, HasSubstr("unknown drag law 'wen_yu'"));
  for (const auto& name : kBuiltIn) EXPECT_THAT(message, HasSubstr(name));
  EXPECT_THAT(message_of([] { make_drag_law(""); }), HasSubstr("unknown drag law ''"));
  EXPECT_THAT(message_of([] { make_drag_law("Beetstra"); }), HasSubstr("known drag laws: stokes, "));
}

// A law added at run time, as a plugin would: 1 % above Stokes (it then also
// passes the DragLawAllLaws properties, which run over every registered law).
class ScaledStokes final : public DragLaw {
 public:
  std::string_view name() const override { return "test_scaled_stokes"; }

 protected:
  double compute_ksl(const DragInput& in) const override { return 1.01 * pfc::models::stokes_ksl(in.mu_f, in.d_p); }
};

TEST(DragLawRegistry, RegistersALawAtRunTimeOnce) {
  const DragLawInfo info{"test_scaled_stokes", "test only", [] { return std::make_unique<ScaledStokes>(); }};
  // Registered once per process (the registry is global and tests may repeat).
  const auto names = drag_law_names();
  if (std::find(names.begin(), names.end(), info.name) == names.end()) register_drag_law(info);
  const auto law = make_drag_law("test_scaled_stokes");
  EXPECT_DOUBLE_EQ(law->ksl({1.0, 1e-3, 1000.0, 1e-3, 0.0}), 1.01 * 9.42477796076938e-6);
  EXPECT_THAT(message_of([&] { register_drag_law(info); }), HasSubstr("'test_scaled_stokes' exists already"));
  EXPECT_THAT(message_of([] {
                register_drag_law({"beetstra", "again", [] { return make_drag_law("stokes"); }});
              }),
              HasSubstr("'beetstra' exists already"));
  EXPECT_THAT(message_of([] {
                register_drag_law({"", "no name", [] { return make_drag_law("stokes"); }});
              }),
              HasSubstr("has no name"));
  EXPECT_THAT(message_of([] { register_drag_law({"test_no_factory", "none", nullptr}); }), HasSubstr("no factory"));
}

TEST(DragLawRegistry, BadInputNamesTheLawTheQuantityAndTheValue) {
  const auto law = make_drag_law("beetstra");
  const DragInput good{0.6, 1e-3, 1000.0, 1e-3, 0.01};
  auto with = [&](auto change) {
    DragInput in = good;
    change(in);
    return message_of([&] { law->ksl(in); });
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(with([](DragInput& in) { in.eps = 0; }), HasSubstr("drag law 'beetstra': fluid volume fraction eps = 0"));
  EXPECT_THAT(with([](DragInput& in) { in.eps = 1.2; }), HasSubstr("eps = 1.2 is outside (0, 1]"));
  EXPECT_THAT(with([&](DragInput& in) { in.eps = nan; }), HasSubstr("eps = nan"));
  EXPECT_THAT(with([](DragInput& in) { in.d_p = 0; }), HasSubstr("particle diameter d_p [m] = 0"));
  EXPECT_THAT(with([&](DragInput& in) { in.rho_f = inf; }), HasSubstr("fluid density rho_f [kg/m3] = inf"));
  EXPECT_THAT(with([](DragInput& in) { in.mu_f = -1e-3; }), HasSubstr("dynamic viscosity mu_f [Pa s] = -0.001"));
  EXPECT_THAT(with([](DragInput& in) { in.mu_f = 0; }), HasSubstr("mu = rho * nu"));
  EXPECT_THAT(with([](DragInput& in) { in.slip = -1; }), HasSubstr("slip speed |u - v| [m/s] = -1"));
  EXPECT_THAT(with([&](DragInput& in) { in.slip = nan; }), HasSubstr("diverged"));
  EXPECT_NO_THROW(law->ksl(good));
  EXPECT_NO_THROW(law->ksl({1.0, 1e-3, 1000.0, 1e-3, 0.0}));  // eps = 1 and zero slip are valid
}

}  // namespace
