"""Writes the SSPs (System Structure and Parameterization 1.0) of HeliElastic with its companion
FMUs into dist/, from dist/HeliElastic.fmu, dist/WindShear.fmu and dist/RateDamper.fmu:

* dist/HeliElastic_WindShear.ssp: HeliElastic (built-in shear off) flying through the
  MIL-F-8785C shear of WindShear (altitude -> WindShear -> wind_north/east/down);
* dist/HeliElastic_RateDamper_WindShear.ssp: the same with RateDamper closing the loop on the
  body rates (p, q, r -> RateDamper -> lateral/longitudinal/pedal deltas).

Every tool wants the parameter values in another place, so each SSP states them (once, from
SYSTEMS below) in all of them:

* inline in each component's ``<ssd:ParameterBindings>`` of SystemStructure.ssd (OSP libcosim
  reads these);
* in ``resources/parameters.ssv``, bound at the system level with names ``component.variable``
  (FMPy's ``simulate_ssp(..., parameter_set=read_ssv(ssp, "resources/parameters.ssv"))`` and
  ecos's named parameter set ``parameters``, ``EcosSimulation(...).init(parameter_set=...)``).

``<ssd:DefaultExperiment>`` gives the start and stop time; the communication step (0.01 s) is
the tools' argument. Python standard library only; archives are reproducible (fixed dates).

    python3 scripts/build-ssp.py [DIST]     (scripts/build-fmu runs it)
"""
import os
import sys
import zipfile
from xml.sax.saxutils import quoteattr

SSD_NS = 'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" ' \
         'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" ' \
         'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'

# the name of the parameter set, in the .ssd (every component's inline set: ecos applies a named
# set to every component that has one of that name) and in resources/parameters.ssv
PARAMETER_SET = "parameters"

# the flight: 70 m/s at 600 m, heading 0.3 rad; the shear blows from the heading
HEADING = 0.3
HELI = {"initial_airspeed": 70.0, "initial_altitude": 600.0, "initial_heading": HEADING,
        "wind_shear_W20": 0.0}  # the built-in shear off: WindShear provides it
SHEAR = {"W20": 5.0, "z0": 0.61, "start_time": 0.5, "heading": HEADING}
DAMPER = {"k_p": 15.0, "k_q": 100.0, "k_r": 100.0}
WINDS = ["wind_north", "wind_east", "wind_down"]
RATES = ["p", "q", "r"]
STICKS = ["lateral_delta", "longitudinal_delta", "pedal_delta"]

# name -> (components [(name, fmu, parameters)], connections [(src, out, dst, in)], stop time)
SYSTEMS = {
    "HeliElastic_WindShear": (
        [("heli", "HeliElastic", HELI), ("shear", "WindShear", SHEAR)],
        [("heli", "altitude", "shear", "altitude")] + [("shear", w, "heli", w) for w in WINDS],
        10.0,
    ),
    "HeliElastic_RateDamper_WindShear": (
        [("heli", "HeliElastic", HELI), ("shear", "WindShear", SHEAR), ("damper", "RateDamper", DAMPER)],
        [("heli", "altitude", "shear", "altitude")] + [("shear", w, "heli", w) for w in WINDS]
        + [("heli", r, "damper", r) for r in RATES] + [("damper", s, "heli", s) for s in STICKS],
        10.0,
    ),
}


def model_variables(fmu):
    """{name: (causality, type)} of an FMU's modelDescription.xml."""
    import xml.etree.ElementTree as ET
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for sv in root.iter("ScalarVariable"):
        ty = next(c.tag for c in sv if c.tag in ("Real", "Integer", "Boolean", "String"))
        out[sv.get("name")] = (sv.get("causality"), ty)
    return out


def value_xml(ty, value):
    if ty == "Boolean":
        return f'<ssv:Boolean value="{str(bool(value)).lower()}"/>'
    if ty == "Integer":
        return f'<ssv:Integer value="{int(value)}"/>'
    return f'<ssv:Real value="{float(value)!r}"/>'


def parameter_set(name, entries, indent):
    """An ssv:ParameterSet element of (name, type, value)."""
    pad = " " * indent
    lines = [f'{pad}<ssv:ParameterSet version="1.0" name={quoteattr(name)}>', f"{pad}  <ssv:Parameters>"]
    for n, ty, v in entries:
        lines.append(f"{pad}    <ssv:Parameter name={quoteattr(n)}>{value_xml(ty, v)}</ssv:Parameter>")
    lines += [f"{pad}  </ssv:Parameters>", f"{pad}</ssv:ParameterSet>"]
    return lines


def ssd(name, components, connections, stop, variables):
    used = {}  # component -> {variable: kind}
    for src, out, dst, inp in connections:
        used.setdefault(src, {})[out] = "output"
        used.setdefault(dst, {})[inp] = "input"
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<ssd:SystemStructureDescription {SSD_NS} version="1.0" name={quoteattr(name)}>',
             f"  <ssd:System name={quoteattr(name)}>",
             "    <ssd:ParameterBindings>",
             '      <ssd:ParameterBinding type="application/x-ssp-parameter-set" source="resources/parameters.ssv"/>',
             "    </ssd:ParameterBindings>",
             "    <ssd:Elements>"]
    for comp, fmu, params in components:
        vars_ = variables[fmu]
        lines.append(f'      <ssd:Component name={quoteattr(comp)} type="application/x-fmu-sharedlibrary" '
                     f'source="resources/{fmu}.fmu">')
        lines.append("        <ssd:Connectors>")
        for var, kind in used.get(comp, {}).items():
            causality, ty = vars_[var]
            assert causality == kind, f"{fmu}.{var} is an {causality}, not an {kind}"
            lines.append(f'          <ssd:Connector name={quoteattr(var)} kind="{kind}"><ssc:{ty}/></ssd:Connector>')
        for var in params:
            assert vars_[var][0] == "parameter", f"{fmu}.{var} is not a parameter"
        lines.append("        </ssd:Connectors>")
        if params:
            lines += ["        <ssd:ParameterBindings>", "          <ssd:ParameterBinding>",
                      "            <ssd:ParameterValues>"]
            lines += parameter_set(PARAMETER_SET, [(p, vars_[p][1], v) for p, v in params.items()], 14)
            lines += ["            </ssd:ParameterValues>", "          </ssd:ParameterBinding>",
                      "        </ssd:ParameterBindings>"]
        lines.append("      </ssd:Component>")
    lines.append("    </ssd:Elements>")
    lines.append("    <ssd:Connections>")
    for src, out, dst, inp in connections:
        lines.append(f"      <ssd:Connection startElement={quoteattr(src)} startConnector={quoteattr(out)} "
                     f"endElement={quoteattr(dst)} endConnector={quoteattr(inp)}/>")
    lines.append("    </ssd:Connections>")
    lines.append("  </ssd:System>")
    lines.append(f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{stop!r}"/>')
    lines.append("</ssd:SystemStructureDescription>")
    return "\n".join(lines) + "\n"


def ssv(name, components, variables):
    entries = [(f"{comp}.{p}", variables[fmu][p][1], v) for comp, fmu, params in components for p, v in params.items()]
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>'] + [
        line.replace("<ssv:ParameterSet ", f"<ssv:ParameterSet {SSD_NS} ", 1) if i == 0 else line
        for i, line in enumerate(parameter_set(PARAMETER_SET, entries, 0))]) + "\n"


def main(dist):
    variables = {}
    for fmu in ("HeliElastic", "WindShear", "RateDamper"):
        path = os.path.join(dist, f"{fmu}.fmu")
        if not os.path.isfile(path):
            sys.exit(f"build-ssp: ERROR: {path} is missing (scripts/build-fmu builds it)")
        variables[fmu] = model_variables(path)
    for name, (components, connections, stop) in SYSTEMS.items():
        files = [("SystemStructure.ssd", ssd(name, components, connections, stop, variables).encode()),
                 ("resources/parameters.ssv", ssv(name, components, variables).encode())]
        for fmu in sorted({f for _, f, _ in components}):
            with open(os.path.join(dist, f"{fmu}.fmu"), "rb") as f:
                files.append((f"resources/{fmu}.fmu", f.read()))
        out = os.path.join(dist, f"{name}.ssp")
        tmp = out + ".tmp"
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
            for arc, data in files:
                info = zipfile.ZipInfo(arc, date_time=(2020, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_STORED if arc.endswith(".fmu") else zipfile.ZIP_DEFLATED
                info.external_attr = 0o644 << 16
                z.writestr(info, data)
        os.replace(tmp, out)
        print(f"build-ssp: {out}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "dist"))
