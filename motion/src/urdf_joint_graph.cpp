#include "urdf_joint_graph.h"

#include <tinyxml.h>  // the XML reader urdfdom itself uses (its public header includes it)

#include <map>

namespace octoclear::motion {
namespace {

std::string linkOf(const TiXmlElement* joint, const char* end) {
  const TiXmlElement* e = joint->FirstChildElement(end);
  const char* link = e ? e->Attribute("link") : nullptr;
  return link ? link : "";
}

}  // namespace

std::string jointGraphProblem(const std::string& urdf_xml) {
  TiXmlDocument doc;
  doc.Parse(urdf_xml.c_str());
  if (doc.Error()) return "";
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return "";
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> (parent, joint)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name_attr = j->Attribute("name");
    const std::string name = name_attr ? name_attr : "";
    const std::string parent = linkOf(j, "parent"), child = linkOf(j, "child");
    if (parent.empty() || child.empty()) continue;  // urdfdom names the missing link
    if (parent == child) return "joint '" + name + "': its parent and its child are the same link '" + child + "'";
    const auto [it, fresh] = parent_of.emplace(child, std::make_pair(parent, name));
    if (!fresh)
      return "link '" + child + "' is the child of two joints ('" + it->second.second + "' and '" + name + "')";
  }
  // Every link has at most one parent now; a walk up from any link ends at a root unless the
  // joints form a loop, which a walk of more steps than there are joints shows.
  for (const auto& [start, unused] : parent_of) {
    std::string link = start;
    for (std::size_t steps = 0; parent_of.count(link); ++steps) {
      if (steps > parent_of.size()) return "the joints form a loop through link '" + start + "'";
      link = parent_of.at(link).first;
    }
  }
  return "";
}

}  // namespace octoclear::motion
