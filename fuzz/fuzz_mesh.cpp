// libFuzzer harness for the mesh reader (docs/testing.md "Fuzzing"): the input is a mesh file, read
// by read_mesh (libfem vtk_io.cpp, through VTK's readers, then check_mesh). An input that starts
// as a legacy VTK file does ("# vtk") is read as .vtk, any other as .vtu.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "cdem/fem/vtk_io.hpp"
#include "contract.hpp"
#include "input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cdem::fuzz::run_contract([&] {
    const bool legacy = size >= 5 && std::memcmp(data, "# vtk", 5) == 0;
    const std::string path = cdem::fuzz::write_input(data, size, "mesh", legacy ? ".vtk" : ".vtu");
    cdem::read_mesh(path);
  });
}
