# pfcFluidFoam: the OpenFOAM fluid participant, built against Debian's OpenFOAM
# v1912 libraries with the headers from its source package (cmake/FindOpenFOAM.cmake).
openfoam_add_application(pfcFluidFoam
  SOURCES
    pfcFluidFoam.C
    particleCoupling.C
    explicitDragLimit.C
    extraCorrectors.C
    divergenceGuard.C
    couplingMonitor.C
    bodyCoupling.C
    pfcBodyStretch.C
    pfcDistributorPressure.C
    meshQuality.C
    voidfraction/voidFractionModel.C
    voidfraction/centreVoidFraction.C
    voidfraction/dividedVoidFraction.C
    voidfraction/gaussianVoidFraction.C
  INCLUDES finiteVolume meshTools surfMesh dynamicMesh dynamicFvMesh functionObjects/forces
  LIBS finiteVolume meshTools surfMesh dynamicMesh dynamicFvMesh forces pfc_client pfc_particle_fluid)
target_include_directories(pfcFluidFoam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# OpenFOAM's run-time folder (etc/controlDict), for runs without its bashrc.
target_compile_definitions(pfcFluidFoam PRIVATE PFC_OPENFOAM_PROJECT_DIR="${OpenFOAM_PROJECT_DIR}")
# OpenFOAM headers are noisy under the project's warnings; its .C files use
# C-style casts and implicit conversions throughout.
target_compile_options(pfcFluidFoam PRIVATE -Wno-unused-parameter)
