/* Proves that the exports of an FMU of the project have the FMI 2.0 signatures (built by
 * tests/c_signatures.rs for HeliElastic, -DHELIELASTIC, and by
 * companions/tests/c_signatures.rs for the companions' binary, -DWINDSHEAR).
 *
 * 1. It includes the STANDARD fmi2Functions.h, which declares every function with the
 *    standard's type (FMI2_Export fmi2DoStepTYPE fmi2DoStep; ...), then the header that cbindgen
 *    generated from the kit's fmi2_exports! macro (src/fmi/export.rs): a declaration whose type
 *    differs from the standard's is a "conflicting types" error.
 * 2. It assigns the address of each exported function to a pointer of the standard's function
 *    type (compiled with -Werror, so any incompatibility fails).
 * 3. It links against the built cdylib and calls it through these pointers, with a real
 *    variadic C logger, for a short run.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmu_exports.h"

#ifndef FMU_GUID
#error "FMU_GUID must be defined"
#endif
#ifndef FMU_RESOURCES
#define FMU_RESOURCES NULL
#endif

static int n_errors = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...) {
    va_list ap;
    (void)env;
    printf("[%s] %s (%d): ", category, name, (int)status);
    va_start(ap, message);
    vprintf(message, ap);
    va_end(ap);
    printf("\n");
    if (status >= fmi2Error) n_errors++;
}

/* every exported function, as a pointer of the standard's type (global, so that the unused
   ones draw no warning); common functions (FMI 2.0 section 2.1) */
fmi2GetTypesPlatformTYPE *pGetTypesPlatform = &fmi2GetTypesPlatform;
fmi2GetVersionTYPE *pGetVersion = &fmi2GetVersion;
fmi2SetDebugLoggingTYPE *pSetDebugLogging = &fmi2SetDebugLogging;
fmi2InstantiateTYPE *pInstantiate = &fmi2Instantiate;
fmi2FreeInstanceTYPE *pFreeInstance = &fmi2FreeInstance;
fmi2SetupExperimentTYPE *pSetupExperiment = &fmi2SetupExperiment;
fmi2EnterInitializationModeTYPE *pEnterInitializationMode = &fmi2EnterInitializationMode;
fmi2ExitInitializationModeTYPE *pExitInitializationMode = &fmi2ExitInitializationMode;
fmi2TerminateTYPE *pTerminate = &fmi2Terminate;
fmi2ResetTYPE *pReset = &fmi2Reset;
fmi2GetRealTYPE *pGetReal = &fmi2GetReal;
fmi2GetIntegerTYPE *pGetInteger = &fmi2GetInteger;
fmi2GetBooleanTYPE *pGetBoolean = &fmi2GetBoolean;
fmi2GetStringTYPE *pGetString = &fmi2GetString;
fmi2SetRealTYPE *pSetReal = &fmi2SetReal;
fmi2SetIntegerTYPE *pSetInteger = &fmi2SetInteger;
fmi2SetBooleanTYPE *pSetBoolean = &fmi2SetBoolean;
fmi2SetStringTYPE *pSetString = &fmi2SetString;
fmi2GetFMUstateTYPE *pGetFMUstate = &fmi2GetFMUstate;
fmi2SetFMUstateTYPE *pSetFMUstate = &fmi2SetFMUstate;
fmi2FreeFMUstateTYPE *pFreeFMUstate = &fmi2FreeFMUstate;
fmi2SerializedFMUstateSizeTYPE *pSerializedFMUstateSize = &fmi2SerializedFMUstateSize;
fmi2SerializeFMUstateTYPE *pSerializeFMUstate = &fmi2SerializeFMUstate;
fmi2DeSerializeFMUstateTYPE *pDeSerializeFMUstate = &fmi2DeSerializeFMUstate;
fmi2GetDirectionalDerivativeTYPE *pGetDirectionalDerivative = &fmi2GetDirectionalDerivative;
/* Co-Simulation functions (FMI 2.0 section 4.2) */
fmi2SetRealInputDerivativesTYPE *pSetRealInputDerivatives = &fmi2SetRealInputDerivatives;
fmi2GetRealOutputDerivativesTYPE *pGetRealOutputDerivatives = &fmi2GetRealOutputDerivatives;
fmi2DoStepTYPE *pDoStep = &fmi2DoStep;
fmi2CancelStepTYPE *pCancelStep = &fmi2CancelStep;
fmi2GetStatusTYPE *pGetStatus = &fmi2GetStatus;
fmi2GetRealStatusTYPE *pGetRealStatus = &fmi2GetRealStatus;
fmi2GetIntegerStatusTYPE *pGetIntegerStatus = &fmi2GetIntegerStatus;
fmi2GetBooleanStatusTYPE *pGetBooleanStatus = &fmi2GetBooleanStatus;
fmi2GetStringStatusTYPE *pGetStringStatus = &fmi2GetStringStatus;

#if defined(HELIELASTIC)
/* HeliElastic: a trimmed start, one step, the getters of every type */
static int run(fmi2Component c, char *report, size_t n) {
    fmi2ValueReference vr_trim = 10, vr_u = 200, vr_nr = 3, vr_file = 15;
    fmi2Boolean yes = fmi2True;
    fmi2Real u = 0.0, t = -1.0;
    fmi2Integer nr = 0;
    fmi2String file = NULL;
    int ok = 1;

    ok &= pSetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK;
    ok &= pSetBoolean(c, &vr_trim, 1, &yes) == fmi2OK;
    ok &= pEnterInitializationMode(c) == fmi2OK;
    ok &= pExitInitializationMode(c) == fmi2OK;
    ok &= pDoStep(c, 0.0, 0.01, fmi2True) == fmi2OK;
    ok &= pGetReal(c, &vr_u, 1, &u) == fmi2OK;
    ok &= pGetInteger(c, &vr_nr, 1, &nr) == fmi2OK && nr == 10;
    ok &= pGetString(c, &vr_file, 1, &file) == fmi2OK && file != NULL && strcmp(file, "uh60a.json") == 0;
    ok &= pGetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK && t > 0.0099 && t < 0.0101;
    snprintf(report, n, "u = %g", u);
    return ok;
}

#elif defined(WINDSHEAR)
/* WindShear (the companions' binary): W20 = 2 m/s blowing from the north, at 100 m, a refused
   Integer set on a model of Reals */
static int run(fmi2Component c, char *report, size_t n) {
    fmi2ValueReference vr_w20 = 0, vr_altitude = 4, vr_north = 5;
    fmi2Real w20 = 2.0, altitude = 100.0, north = 0.0, t = -1.0;
    fmi2Integer one = 1;
    int ok = 1;

    ok &= pSetReal(c, &vr_w20, 1, &w20) == fmi2OK;
    ok &= pSetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 10.0) == fmi2OK;
    ok &= pEnterInitializationMode(c) == fmi2OK;
    ok &= pExitInitializationMode(c) == fmi2OK;
    ok &= pSetReal(c, &vr_altitude, 1, &altitude) == fmi2OK;
    ok &= pDoStep(c, 0.0, 1.0, fmi2True) == fmi2OK;
    /* from the north (heading 0) the wind blows south: north component -W(h), |W| > W20 above 20 ft */
    ok &= pGetReal(c, &vr_north, 1, &north) == fmi2OK && north < -w20;
    ok &= pGetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK && t == 1.0;
    ok &= pSetInteger(c, &vr_w20, 1, &one) == fmi2Error && n_errors == 1;
    snprintf(report, n, "wind_north = %g", north);
    return ok;
}

#else
#error "define the model to run: HELIELASTIC or WINDSHEAR"
#endif

int main(void) {
    fmi2CallbackFunctions cb;
    fmi2Component c;
    fmi2Boolean terminated = fmi2True;
    fmi2FMUstate s = NULL;
    size_t size = 0;
    char report[64] = "";
    int ok;

    if (strcmp(pGetVersion(), fmi2Version) != 0) { printf("version %s\n", pGetVersion()); return 1; }
    if (strcmp(pGetTypesPlatform(), fmi2TypesPlatform) != 0) { printf("platform %s\n", pGetTypesPlatform()); return 1; }
    memset(&cb, 0, sizeof cb);
    cb.logger = logger;
    c = pInstantiate("c", fmi2CoSimulation, "{wrong}", FMU_RESOURCES, &cb, fmi2False, fmi2True);
    if (c != NULL || n_errors != 1) { printf("a wrong GUID was accepted\n"); return 1; }
    n_errors = 0;
    c = pInstantiate("c", fmi2CoSimulation, FMU_GUID, FMU_RESOURCES, &cb, fmi2False, fmi2False);
    if (c == NULL) { printf("fmi2Instantiate failed\n"); return 1; }
    ok = run(c, report, sizeof report);
    ok &= pGetBooleanStatus(c, fmi2Terminated, &terminated) == fmi2OK && terminated == fmi2False;
    ok &= pGetFMUstate(c, &s) == fmi2OK && s != NULL;
    ok &= pSerializedFMUstateSize(c, s, &size) == fmi2OK && size > 16;
    ok &= pFreeFMUstate(c, &s) == fmi2OK && s == NULL;
    /* a refused call: the message goes through the variadic logger with %% escaped */
    n_errors = 0;
    ok &= pCancelStep(c) == fmi2Error && n_errors == 1;
    ok &= pTerminate(c) == fmi2OK;
    ok &= pReset(c) == fmi2OK;
    pFreeInstance(c);
    if (!ok) { printf("a call failed\n"); return 1; }
    printf("signatures and calls OK (%s)\n", report);
    return 0;
}
