// minidem's names for the host kit's contact law (include/dembreak/host, SPEC §13): the batch law
// as contact_law, the elastic constants of a body as elastic_constants, and vec3.
#pragma once

#include <dembreak/host/contact_constants.hpp>
#include <dembreak/host/hertz_mindlin.hpp>
#include <dembreak/host/rayleigh_time.hpp>
#include <dembreak/material.hpp>

namespace minidem {

using vec3 = dembreak::host::vec3;
using elastic_constants = dembreak::elastic_params; // E, ν

namespace contact_law {
using namespace dembreak::host::hertz_mindlin;
using dembreak::host::rayleigh_time;
} // namespace contact_law

} // namespace minidem
