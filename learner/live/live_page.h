#pragma once
// The live view's page (learner/live/page.html, compiled in by CMake).
namespace irvic::learner::live {
extern const char* const kLivePage;
}
