file(GLOB PFC_BENCHMARKS CONFIGURE_DEPENDS bench_*.cpp)
foreach(src ${PFC_BENCHMARKS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pfc_coupler pfc_client benchmark::benchmark CLI11::CLI11)
endforeach()

# bench_fluidized_bed (a script) runs this baseline: LIGGGHTS alone with recorded
# forces. It links libliggghts and MPI only, no pfc library.
if(LIGGGHTS_FOUND)
  add_executable(bench-liggghts-alone liggghts_alone.cpp)
  target_link_libraries(bench-liggghts-alone PRIVATE LIGGGHTS::liggghts MPI::MPI_C)
  target_compile_definitions(bench-liggghts-alone PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
