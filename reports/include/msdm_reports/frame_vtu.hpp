#pragma once
// Frames of a simulation for ParaView: the active sites at their current positions with the
// bonds between them (failed and cut ones flagged), and a .pvd collection that plays them in time.

#include "msdm/lattice.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace msdm::reports {

// Point data: site_id (the lattice index, stable across frames), body, phase, velocity_m_s,
// speed_m_s; cell data (bond lines): bond_failed (failed by
// the bond law), bond_cut (cut when a worn piece was taken out), bond_plastic_strain. Removed
// (worn) sites are left out.
void write_frame_vtu(const std::filesystem::path& path, const Lattice& lat);

// A ParaView collection: (time in s, file name relative to the .pvd) per frame.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& frames);

} // namespace msdm::reports
