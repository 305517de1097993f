#pragma once
/// @file
/// The old path of rope/planner_ompl/planner_registry.h (rope::planner_ompl's headers now live under
/// their own folder); kept so that code written against it still builds.
#include "rope/planner_ompl/planner_registry.h"
