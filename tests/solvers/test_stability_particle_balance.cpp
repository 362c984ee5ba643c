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
  // The DEM box reaches 10 mm above the fluid mesh: particle 2 starts there,
  // particle 1 settles inside the mesh.
  edit(dir / "dem/in.liggghts", R"(block 0 0.01 0 0.05 0 0.01)", "block 0 0.01 0 0.06 0 0.01");
  edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005 units box)",
       "create_atoms 1 single 0.005 0.04 0.005 units box\ncreate_atoms 1 single 0.005 0.058 0.005 units box");
  edit(dir / "dem/in.liggghts", R"(set\s+atom 1 diameter)", "set atom * diameter");
  edit(dir / "fluid/constant/couplingProperties", R"(outsideParticles\s+\w+;)", "outsideParticles remove;");
  edit(dir / "case.yaml", R"(end: [0-9.eE+-]+)", "end: 0.01");
  edit(dir / "case.yaml", R"(offers: \[particle_forces\])", "offers: [particle_forces, particle_removals]");
  edit(dir / "case.yaml", R"(needs: \[particle_forces\])", "needs: [particle_forces, particle_removals]");
  edit(dir / "case.yaml", R"(args: \[--script, in.liggghts\])", "args: [--script, in.liggghts, --remove-outside]");
  const PfcRun r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 2, inserted 0, removed on request 1, lost 0, at the end 1"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("WARNING"), std::string::npos) << r.output;
}
