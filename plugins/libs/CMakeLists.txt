# Libraries that plugins and tools share (docs/plugins.md, "Shared libraries"). Each folder is
# one library with its own include folder and target, added in dependency order. A library
# whose packages are missing is left out (with a message) rather than failing the configure:
# the plugins that need it say so themselves, and the rest build. EXCLUDE_FROM_ALL: a library
# is built only when a plugin, tool, test or benchmark that is built links it.
add_subdirectory(csg EXCLUDE_FROM_ALL)       # target csg_core: the CSG tree (docs/csg.md)
add_subdirectory(brep EXCLUDE_FROM_ALL)      # target brep: boundary representations (CGAL)
add_subdirectory(levelset EXCLUDE_FROM_ALL)  # target levelset: OpenVDB level sets
add_subdirectory(csg_brep EXCLUDE_FROM_ALL)  # target csg_brep: CSG trees to B-reps (the three above)
add_subdirectory(terrain EXCLUDE_FROM_ALL)   # target terrain_generator: height fields (docs/terrain.md)
add_subdirectory(fic EXCLUDE_FROM_ALL)       # target fic: fractal image compression (docs/fic.md)
add_subdirectory(anim2d EXCLUDE_FROM_ALL)    # target anim2d: sprites and morphing (docs/2d-animation.md)
add_subdirectory(spatial EXCLUDE_FROM_ALL)   # target spatial: octree queries (docs/acceleration.md)
add_subdirectory(spheres EXCLUDE_FROM_ALL)   # target sphere_set: many spheres as one Shape (point clouds, particles)
add_subdirectory(subdivision EXCLUDE_FROM_ALL) # target subdivision: Catmull-Clark cages through OpenSubdiv (docs/subdivision.md)
