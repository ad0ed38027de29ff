#pragma once
// A check of a legacy .vtk mesh file before VTK 9.1's reader sees it (vtk_legacy_check.cpp).
#include <string>

namespace cdem {

// Throws InputError, naming the file, for the malformed sections on which VTK 9.1's
// vtkUnstructuredGridReader crashes or allocates without bound: a FIELD section in the dataset; a
// POINTS, CELLS or CELL_TYPES count that the file is too short to hold; a CELLS section (the format
// before version 5) whose cell sizes do not add up to its size; CELL_TYPES counting other cells
// than CELLS. Anything else is left to VTK's reader, which reports it.
void check_legacy_mesh_file(const std::string& path);

}  // namespace cdem
