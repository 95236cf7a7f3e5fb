// dembreak: particle breakage for discrete-element codes (umbrella header).
#pragma once

#include "appearance.hpp"
#include "damage.hpp"
#include "energy_split.hpp"
#include "errors.hpp"
#include "fracture_energy.hpp"
#include "material.hpp"
#include "random.hpp"
#include "t10.hpp"
#include "version.hpp"
