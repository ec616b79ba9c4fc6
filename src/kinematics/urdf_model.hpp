#pragma once
/// @file
/// Library-internal (not installed): the one place a URDF document is parsed, and a Chain built
/// from an already-parsed model, so that a scene parses each URDF file once and builds both the
/// kinematic chain and the link geometry from the same urdf::Model. Keeps urdfdom types out of
/// the public headers.

#include <string>

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include "multiarm/kinematics/chain.hpp"

namespace multiarm::kinematics::detail {

/// Parses URDF text (urdfdom), its console messages captured rather than printed; counts the
/// parse (urdfParseCount()). @throws multiarm::Error "<source_name>: malformed URDF: ..." on failure.
urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& xml, const std::string& source_name);

/// The Chain of Chain::fromUrdfString, from a parsed model (no parsing).
Chain chainFromModel(const urdf::ModelInterface& model, const std::string& source_name,
                     const std::string& root_link = "", const std::string& tip_link = "");

}  // namespace multiarm::kinematics::detail
