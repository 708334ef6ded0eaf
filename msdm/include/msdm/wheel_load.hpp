#pragma once
// The wheel's load on one grain of a rubber-wheel case, in closed form: what the abrasion run
// applies and what the FEM's snapshots press with (msdm-fem), from the case alone.

#include "msdm/g65_case.hpp"
#include "msdm/wheel.hpp"

namespace msdm {

// The Hertz line contact of the case's wheel (physical preset; zero for the thesis presets,
// whose load profile is in relative units).
HertzLineContact wheel_contact(const G65Case& c);

// The load on a grain whose centre is x_m from the contact centre: the Hertz pressure over the
// grain's width and the slice's thickness, times the load-sharing factor (physical preset); the
// thesis code's profile 1.2 sqrt(L)/5 sqrt(1 - s^2) 4/9 over round(29 sqrt(L)) sites (thesis).
double grain_load_N(const G65Case& c, const HertzLineContact& h, double x_m);

// The share of that load a grain carries after the wheel has carried it travel_m into the
// specimen: a half cosine from 0 to 1 over ramp_m (smooth at both ends, so the grain is loaded
// without a jolt), 1 beyond it and for ramp_m = 0 (wheel.entry_ramp_spacings; docs/g65.md).
double entry_ramp_factor(double travel_m, double ramp_m);

// specimen.nx = "contact" (physical preset): the fewest sites (odd, so a column sits on the
// contact centre) for which a grain's centre starts and ends its pass outside the contact, its
// seeded entry jitter of up to one spacing included, so the grain is loaded from zero along the
// Hertz profile instead of entering a window of the contact under most of its peak load
// (docs/g65.md, "The window's entry against a specimen that spans the contact"). Uses the
// case's spacing and grain before refinement (the refined specimen is then as wide).
int contact_spanning_nx(const G65Case& c);

} // namespace msdm
