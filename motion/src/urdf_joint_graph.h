#pragma once
// The joints of a URDF must form a tree. urdfdom builds its link tree from shared pointers
// before it checks that, so a joint whose parent is its own child, or joints that close a loop,
// leave a cycle of pointers it never frees. The loader asks this first and refuses such a file.
#include <string>

namespace octoclear::motion {

/// What is wrong with the joint graph of `urdf_xml` ("" when nothing is, or when the text is
/// not a URDF this check can read: urdfdom then says what is wrong): a joint whose parent and
/// child are one link, a link that is the child of two joints, or joints that form a loop.
std::string jointGraphProblem(const std::string& urdf_xml);

}  // namespace octoclear::motion
