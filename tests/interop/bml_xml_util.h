// Reading the BML exports back with libxml2 in the BML tests: an element's name and attributes.
#pragma once

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <string>

namespace mien::interop::testing {

// The attribute `name` of `n`, or "" when it has none.
inline std::string Attr(xmlNodePtr n, const char* name) {
  xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
  std::string s = v ? reinterpret_cast<const char*>(v) : "";
  xmlFree(v);
  return s;
}

// The local name of element `n`.
inline std::string Name(xmlNodePtr n) { return reinterpret_cast<const char*>(n->name); }

}  // namespace mien::interop::testing
