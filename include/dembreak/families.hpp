// Fragment families and the family table (SPEC §7; das Chagas 2019, III.2.3, III.3, Table III.1).
//
// A family is a list of counts c_i of fragments of relative size D_i = r^i (fragment diameter
// D_i·d), i = 1..n_c. The headers of families/, one role each:
// - params.hpp:    the parameters and the rule by value (rule, rule_named);
// - classes.hpp:   the size classes D_i and mass fractions w_i at one t10;
// - binomial.hpp:  binomial sampling of the counts, mean μ_i = w_i/D_i³;
// - set.hpp:       the families of one t10 and how one is drawn;
// - batch.hpp:     SPEC §7's batch rule (batches within ±5 % of theory, uniform draws);
// - weighted.hpp:  the weighted and capped rules and their maximum-entropy solver;
// - rule.hpp:      the rules as policies (batch_rule, weighted_rule, capped_rule,
//                  selectable_rule), generate;
// - selection.hpp: the selection of a grid value as policies (nearest, stochastic_rounding);
// - table.hpp:     the family table.
#pragma once

#include "appearance.hpp" // the default appearance model, which the table was built from

#include "families/batch.hpp"
#include "families/binomial.hpp"
#include "families/classes.hpp"
#include "families/params.hpp"
#include "families/rule.hpp"
#include "families/selection.hpp"
#include "families/set.hpp"
#include "families/table.hpp"
#include "families/weighted.hpp"
