#include "src/diagram/diagram.hpp"

namespace algvor {

const char* to_string(Certificate c) {
    switch (c) {
    case Certificate::interval:
        return "interval";
    case Certificate::ball:
        return "ball";
    case Certificate::exact:
        return "exact";
    case Certificate::unresolved:
        break;
    }
    return "unresolved";
}

} // namespace algvor
