#pragma once
// The methods, one line each: the MethodConfig oneof case, and the folder
// common/methods/NAME/ whose NAME_config.cpp (torch-free validation),
// NAME_entry.cpp (the actor's side) and NAME_learner_entry.cpp (the
// learner's) define its entries, and whose sources.cmake lists its files.
// Adding a method: docs/adding_things.md, "A method".
#define IRVIC_METHODS(X) \
  X(kGoal, goal)         \
  X(kOptions, options)   \
  X(kInfobot, infobot)
