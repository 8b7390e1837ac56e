# Libraries that plugins and tools share, each with its own target and include folder.
add_subdirectory(fic)
