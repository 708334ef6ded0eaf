#pragma once
// Wear accounting (model.md section 3, "Wear"): connected components over intact bonds.
// Whatever part of the specimen is no longer connected to its fixed boundary is worn; the
// thesis code's count (sites whose every bond is broken) is kept as an option and reported
// beside it. Removing a site breaks its bonds, fixes it and takes it out of contact.

#include "msdm/lattice.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace msdm {

// Component label of every active site of body 'b' over live bonds (-1: other body or
// inactive); labels are numbered from 0 in order of their lowest site index.
std::vector<std::int32_t> label_components(const Lattice& lat, std::size_t b, std::size_t& count);

// Active sites of body b not connected through live bonds to any fixed site of it.
std::vector<std::size_t> detached_from_anchors(const Lattice& lat, std::size_t b);

// Active, free sites of body b with no live bond left (the thesis's worn site).
std::vector<std::size_t> isolated_sites(const Lattice& lat, std::size_t b);

// The height (reference y, m) of the worn surface a wheel of contact half-width 'half_width_m'
// presses at x_m: the mean, over the columns i_first..i_last of body b whose reference x lies
// within the half-width of x_m, of the reference height of each column's topmost active site
// (a column worn through counts its bottom row). The window is clipped to those columns and
// never narrower than the nearest column. On a body periodic along x, distances are to the
// columns' nearest images (a half-width over half the period takes every column).
double worn_surface_y(const Lattice& lat, std::size_t b, int i_first, int i_last, double x_m,
                      double half_width_m);

// Takes sites out of the simulation (see above).
void remove_sites(Lattice& lat, const std::vector<std::size_t>& sites);

} // namespace msdm
