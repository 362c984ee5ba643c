// The DEM's particle balance with the real solvers: particles the fluid asks to
// remove (outsideParticles remove -> particle_removals -> pfc-liggghts
// --remove-outside) are removals on request, not lost particles; the run's
// summary states the balance and the run is a plain success.
#include <gtest/gtest.h>

#include "solver_test_support.hpp"

using namespace pfc::test;

TEST(StabilityParticleBalance, ParticlesRemovedOnRequestAreCountedAsSuchNotAsLost) {
  if (!fs::exists(fs::path(PFC_BIN_DIR) / "pfcFluidFoam") || !fs::exists(fs::path(PFC_BIN_DIR) / "pfc-liggghts"))
    GTEST_SKIP() << "pfcFluidFoam or pfc-liggghts not built";
  const fs::path dir = copy_case_inputs("settling_sphere", "balance", {"case.yaml"});
  make_one_of_two_particles_removed_outside(dir);
  const PfcRun r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 2, inserted 0, removed on request 1, lost 0, at the end 1"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("WARNING"), std::string::npos) << r.output;
}
