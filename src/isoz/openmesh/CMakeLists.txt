# isoz_openmesh: OpenMesh half-edge meshes for topology checks and mesh file I/O.
# (Defines target isoz_openmesh, linking isoz_dc, OpenMeshCore, OpenMeshTools, ZLIB::ZLIB.)
