#pragma once
// The mesh input of the stages that take a mesh (geodesics, sampling, symmetry, evaluation, colouring): a mesh
// file (OFF, PLY, OBJ, MAT) or a spectrum artifact, whose /mesh group holds the mesh the spectrum was computed
// on (scaled to unit area); only that group is read, not the whole spectrum.
#include <string>

#include "mesh/mesh.hpp"

namespace rfcorr::spectral {

/// Reads the mesh of `path`: a spectrum artifact when the name ends in .h5 or .hdf5 (its /mesh/vertices
/// float64 [n,3] and /mesh/faces int32 [m,3]), otherwise a mesh file (mesh::read_mesh). The mesh is checked
/// (mesh::check_mesh): unusable meshes are an InputError, questionable findings are warnings.
/// @param[in] path  the file
/// @return the mesh, in the units of the file (a spectrum's mesh has unit area)
mesh::TriMesh load_mesh(const std::string& path);

/// Whether `path` names an HDF5 file by its extension (.h5, .hdf5, any case).
bool is_hdf5_path(const std::string& path);

}  // namespace rfcorr::spectral
