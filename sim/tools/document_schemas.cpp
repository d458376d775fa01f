#include "tools/document_schemas.h"

#include "contract/progress_document.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "contract/spec_answer.h"

namespace wetsim {

nlohmann::json document_schemas() {
  using namespace wetcontract;
  const auto with_header = [](nlohmann::json s, const char* title) {
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    s["title"] = title;
    return s;
  };
  return {{kResultFile, with_header(document_schema<ResultDocument>(""), kResultFile)},
          {kProgressFile, with_header(document_schema<ProgressDocument>(""), kProgressFile)},
          {"spec --batch",
           with_header(document_schema<SpecAnswer>(""), "an answer of wetsim spec --batch")}};
}

}  // namespace wetsim
