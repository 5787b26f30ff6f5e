#include "bondline/core/field_issue.hpp"

namespace bondline {

std::string joinFieldIssues(const std::vector<FieldIssue>& issues) {
  std::string text;
  for (const FieldIssue& issue : issues) text += (text.empty() ? "" : "; ") + issue.text();
  return text;
}

std::vector<FieldIssue> prefixFieldIssues(std::vector<FieldIssue> issues, const std::string& prefix) {
  if (prefix.empty()) return issues;
  for (FieldIssue& issue : issues) issue.field = issue.field.empty() ? prefix : prefix + "." + issue.field;
  return issues;
}

}  // namespace bondline
