#include "msdm_reports/vtu_check.hpp"

#include "msdm/input_error.hpp"

#include <fmt/format.h>
#include <map>
#include <set>
#include <vtkAbstractArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSet.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLMultiBlockDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace msdm::reports {

namespace fs = std::filesystem;

namespace {

std::string vtk_type(int t) {
  switch (t) {
  case VTK_DOUBLE:
    return "float64";
  case VTK_FLOAT:
    return "float32";
  case VTK_INT:
    return "int32";
  case VTK_UNSIGNED_CHAR:
    return "uint8";
  case VTK_STRING:
    return "string";
  default:
    return fmt::format("VTK type {}", t);
  }
}

// One array as the file holds it.
struct Found {
  VtuData where;
  std::string name, type;
  int components;
};

void collect(vtkFieldData* data, VtuData where, std::vector<Found>& out) {
  if (!data)
    return;
  for (int k = 0; k < data->GetNumberOfArrays(); ++k) {
    vtkAbstractArray* a = data->GetAbstractArray(k);
    out.push_back({where, a->GetName() ? a->GetName() : "", vtk_type(a->GetDataType()),
                   a->GetNumberOfComponents()});
  }
}

void collect(vtkDataSet* g, std::vector<Found>& out) {
  collect(g->GetPointData(), VtuData::point, out);
  collect(g->GetCellData(), VtuData::cell, out);
  collect(g->GetFieldData(), VtuData::field, out);
}

bool is_pattern(std::string_view name) {
  return name.find('{') != std::string_view::npos;
}

// Whether 'name' is what the pattern stands for: its text as written, each "{...}" any
// non-empty run of characters.
bool matches(std::string_view pattern, std::string_view name) {
  const std::size_t open = pattern.find('{');
  if (open == std::string_view::npos)
    return pattern == name;
  const std::size_t close = pattern.find('}', open);
  if (close == std::string_view::npos || !name.starts_with(pattern.substr(0, open)))
    return false;
  const std::string_view rest = pattern.substr(close + 1);
  for (std::size_t end = open + 1; end <= name.size(); ++end)
    if (matches(rest, name.substr(end)))
      return true;
  return false;
}

std::string prefix(const std::string& what) {
  return what.empty() ? what : what + ": ";
}

// The problems of one set of arrays ('what' names it in the messages) against a declaration.
void compare(const std::vector<Found>& found, const std::vector<VtuArray>& declared,
             const std::string& what, std::vector<std::string>& problems) {
  std::set<std::string_view> seen;
  for (const Found& f : found) {
    const VtuArray* d = nullptr;
    for (const VtuArray& a : declared)
      if (a.name == f.name)
        d = &a;
    // Among the patterns the name fits, the first of its place and type, else the first.
    for (const VtuArray& a : declared)
      if (!d && is_pattern(a.name) && a.where == f.where && a.type == f.type &&
          matches(a.name, f.name))
        d = &a;
    for (const VtuArray& a : declared)
      if (!d && is_pattern(a.name) && matches(a.name, f.name))
        d = &a;
    if (!d) {
      problems.push_back(
          fmt::format("{}{} data '{}': not declared", prefix(what), to_string(f.where), f.name));
      continue;
    }
    seen.insert(d->name);
    if (d->where != f.where || d->components != f.components || d->type != f.type)
      problems.push_back(fmt::format("{}'{}': is {} data, {} x {}; declared {} data, {} x {}",
                                     prefix(what), f.name, to_string(f.where), f.type, f.components,
                                     to_string(d->where), d->type, d->components));
  }
  for (const VtuArray& a : declared)
    if (!is_pattern(a.name) && !a.optional && !seen.count(a.name))
      problems.push_back(fmt::format("{}{} data '{}': declared but not written", prefix(what),
                                     to_string(a.where), a.name));
}

// A reader of type Reader that has read 'p'; msdm::InputError naming the file when it is not
// there or not of the reader's kind ('kind' says which).
template <class Reader> vtkSmartPointer<Reader> read_vtk(const fs::path& p, std::string_view kind) {
  std::error_code ec;
  auto reader = vtkSmartPointer<Reader>::New();
  if (!fs::is_regular_file(p, ec) || !reader->CanReadFile(p.c_str()))
    throw InputError({p.string(), 0}, "--check", p.string(), fmt::format("an existing {}", kind));
  reader->SetFileName(p.c_str());
  reader->Update();
  return reader;
}

} // namespace

std::vector<std::string> check_vtu_arrays(const fs::path& vtu,
                                          const std::vector<VtuArray>& arrays) {
  const auto reader = read_vtk<vtkXMLUnstructuredGridReader>(vtu, "VTK unstructured grid (.vtu)");
  std::vector<Found> found;
  collect(reader->GetOutput(), found);
  std::vector<std::string> problems;
  compare(found, arrays, "", problems);
  return problems;
}

std::vector<std::string> check_vtm_arrays(const fs::path& vtm, const std::vector<VtuArray>& root,
                                          const std::vector<VtuArray>& block) {
  const auto reader = read_vtk<vtkXMLMultiBlockDataReader>(vtm, "VTK multiblock (.vtm)");
  auto* mb = vtkMultiBlockDataSet::SafeDownCast(reader->GetOutput());
  std::vector<std::string> problems;
  if (!mb) {
    problems.push_back("not a multiblock data set");
    return problems;
  }
  std::vector<Found> top;
  collect(mb->GetFieldData(), VtuData::field, top);
  compare(top, root, "", problems);
  for (unsigned k = 0; k < mb->GetNumberOfBlocks(); ++k) {
    const char* name =
        mb->HasMetaData(k) ? mb->GetMetaData(k)->Get(vtkCompositeDataSet::NAME()) : nullptr;
    const std::string what = fmt::format("block '{}'", name ? name : std::to_string(k));
    auto* ds = vtkDataSet::SafeDownCast(mb->GetBlock(k));
    if (!ds) {
      problems.push_back(what + ": not a data set");
      continue;
    }
    std::vector<Found> found;
    collect(ds, found);
    compare(found, block, what, problems);
  }
  return problems;
}

int report_vtk_check(const fs::path& written, const std::vector<std::string>& problems,
                     std::size_t n_declared) {
  for (const std::string& p : problems)
    fmt::print("{}: {}\n", written.string(), p);
  if (problems.empty())
    fmt::print("{}: as declared ({} arrays)\n", written.string(), n_declared);
  return problems.empty() ? 0 : 1;
}

} // namespace msdm::reports
