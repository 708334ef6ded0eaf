#pragma once
// One comparison's fields as a block of the report's VTK multiblock and of its maps: the MSDM
// and FEM volumetric strains on the same sites, their difference, the contact window, and the
// metrics as field data. The strain suite's report and the figures build it here, once.

#include "msdm_reports/field_report.hpp"
#include "msdm_reports/vtu_schema.hpp"
#include "msdm_validation/strain_suite.hpp"

#include <string>
#include <vector>

namespace msdm::validation {

reports::FieldBlock strain_block(const std::string& name, const SiteField& msdm_field,
                                 const std::vector<double>& fem, const FieldMetrics& whole,
                                 const FieldMetrics& window,
                                 const std::vector<double>& grain_frame = {},
                                 const std::vector<double>& time_window = {},
                                 const std::vector<double>& at_rest = {});

// report.vtm's arrays, declared once (`msdm-validate schema report.vtm [--check WRITTEN]`): the
// root's field data (the metrics and gates, named after the comparisons: patterns) and each
// block's arrays, which strain_block() creates from this list.
const std::vector<reports::VtuArray>& report_vtm_root_arrays();
const std::vector<reports::VtuArray>& strain_block_arrays();

} // namespace msdm::validation
