#pragma once
// Reading a run's output as ParaView does, for the tests: a .pvd collection through VTK's XML
// parser, and its frames through VTK's XML unstructured grid reader (the reader ParaView's own
// .vtu reader is built on).
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace cdem::test {

// The DataSet entries of a .pvd, parsed with VTK's XML parser (so the file must be valid XML).
struct PvdEntry {
  double time;
  int part;
  std::string file;
};
inline std::vector<PvdEntry> parse_pvd(const std::string& path) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  EXPECT_EQ(parser->Parse(), 1) << path;
  vtkXMLDataElement* root = parser->GetRootElement();
  EXPECT_NE(root, nullptr) << path;
  if (!root) return {};
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  EXPECT_NE(collection, nullptr) << path;
  if (!collection) return {};
  std::vector<PvdEntry> entries;
  for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* ds = collection->GetNestedElement(i);
    EXPECT_STREQ(ds->GetName(), "DataSet");
    const char* t = ds->GetAttribute("timestep");
    const char* p = ds->GetAttribute("part");
    const char* f = ds->GetAttribute("file");
    EXPECT_TRUE(t && p && f) << path << " entry " << i;
    if (t && p && f) entries.push_back({std::strtod(t, nullptr), std::atoi(p), f});
  }
  return entries;
}

// Counts the errors a VTK reader reports (it prints them and carries on otherwise).
class VtkErrorCount : public vtkCommand {
 public:
  static VtkErrorCount* New() { return new VtkErrorCount; }
  void Execute(vtkObject*, unsigned long, void*) override { ++errors; }
  int errors = 0;
};

// A .vtu read whole with vtkXMLUnstructuredGridReader; null (with a test failure) if the reader
// cannot read it or reports an error, as for a truncated file.
inline vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path) {
  vtkNew<VtkErrorCount> count;
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->AddObserver(vtkCommand::ErrorEvent, count);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, count);
  reader->SetParserErrorObserver(count);
  if (!reader->CanReadFile(path.c_str())) {
    ADD_FAILURE() << path << ": not a VTK XML unstructured grid";
    return nullptr;
  }
  reader->SetFileName(path.c_str());
  reader->Update();
  if (count->errors > 0 || reader->GetErrorCode() != 0) {
    ADD_FAILURE() << path << ": VTK's reader reported " << count->errors << " error(s)";
    return nullptr;
  }
  vtkSmartPointer<vtkUnstructuredGrid> g = reader->GetOutput();
  return g;
}

// The array `name` of point or cell data, with a test failure if it is missing, has another
// number of components or holds a non-finite value.
inline vtkDataArray* finite_array(vtkFieldData* data, const char* name, int components, const std::string& where) {
  vtkDataArray* a = data->GetArray(name);
  EXPECT_NE(a, nullptr) << where << ": no array '" << name << "'";
  if (!a) return nullptr;
  EXPECT_EQ(a->GetNumberOfComponents(), components) << where << ": " << name;
  for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      if (!std::isfinite(a->GetComponent(t, c))) {
        ADD_FAILURE() << where << ": " << name << " tuple " << t << " is not finite";
        return a;
      }
  return a;
}

}  // namespace cdem::test
