// The fuzzylite side of the comparison: load an FLL engine, evaluate rows, time it.
#include <fl/Headers.h>

#include <chrono>
#include <cstring>
#include <string>

extern "C" {

void* flp_load(const char* fll, char* err, size_t errlen) {
    try {
        fl::Engine* e = fl::FllImporter().fromString(fll);
        std::string status;
        if (!e->isReady(&status)) {
            std::strncpy(err, status.c_str(), errlen - 1);
            err[errlen - 1] = 0;
        }
        return e;
    } catch (std::exception& ex) {
        std::strncpy(err, ex.what(), errlen - 1);
        err[errlen - 1] = 0;
        return nullptr;
    }
}

void flp_free(void* e) { delete static_cast<fl::Engine*>(e); }

size_t flp_inputs(void* e) { return static_cast<fl::Engine*>(e)->numberOfInputVariables(); }
size_t flp_outputs(void* e) { return static_cast<fl::Engine*>(e)->numberOfOutputVariables(); }

// Evaluate `rows` rows `repeats` times; the last pass's outputs go to `out`. Returns the
// seconds of all passes.
double flp_eval(void* ev, const double* in, size_t rows, double* out, size_t repeats) {
    fl::Engine* e = static_cast<fl::Engine*>(ev);
    const size_t ni = e->numberOfInputVariables(), no = e->numberOfOutputVariables();
    auto start = std::chrono::steady_clock::now();
    for (size_t r = 0; r < repeats; ++r) {
        for (size_t k = 0; k < rows; ++k) {
            for (size_t i = 0; i < ni; ++i) e->getInputVariable(i)->setValue(in[k * ni + i]);
            e->process();
            for (size_t o = 0; o < no; ++o) out[k * no + o] = e->getOutputVariable(o)->getValue();
        }
    }
    auto end = std::chrono::steady_clock::now();
    return std::chrono::duration<double>(end - start).count();
}
}
