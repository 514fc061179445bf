# The instruction sets the kernels are compiled for and the run-time choice among them (docs/kernels.md).
target_sources(ugvr_core PRIVATE isa.cpp)
