# One folder per stage of the data's way: mesh input -> partition -> projection -> merging/compositing ->
# image output, plus the parallel runtime that runs the stages and the reference renderer that checks them;
# src/common holds what several stages share (headers, and the huge-page allocator).
add_subdirectory(common)
add_subdirectory(isa)
add_subdirectory(io)
add_subdirectory(mesh)
add_subdirectory(scene)
add_subdirectory(partition)
add_subdirectory(projection)
add_subdirectory(merging)
add_subdirectory(runtime)
add_subdirectory(reference)
add_subdirectory(output)
if(UGVR_HAVE_MPI)
  add_subdirectory(distributed)
endif()
