add_subdirectory(basic)
add_subdirectory(sources)
add_subdirectory(synth)
