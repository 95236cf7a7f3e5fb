// dembreak: particle breakage for discrete-element codes (umbrella header).
#pragma once

#include "appearance.hpp"
#include "breakage_model.hpp"
#include "compression.hpp"
#include "concepts.hpp"
#include "damage.hpp"
#include "energy_split.hpp"
#include "errors.hpp"
#include "families.hpp"
#include "fracture_energy.hpp"
#include "mass_balance.hpp"
#include "material.hpp"
#include "packing.hpp"
#include "random.hpp"
#include "t10.hpp"
#include "version.hpp"
