#!/usr/bin/env python3
"""Writes tools/demo/track.nmea: the NMEA 0183 track replayed by `paroll daemon --demo`.

The App 3 ship at 22 kn through the water (a 0.5 kn current makes the speed over ground differ),
waves from the north: she steers 090° (beam seas, β 90°) for 2 min, turns at 0.2°/s to 150°
(β 30°, into the stern-quartering region to avoid of the demo database at Hs 7 m, Tp 12.5 s),
holds 2 min, and turns back to 090°. One second per fix: RMC (time, position, SOG, COG), HDT
(gyro), VHW (log), as a bridge network carries them. Deterministic: run it again, same file.
"""
import math
import pathlib


def nmea(body: str) -> str:
    cs = 0
    for c in body.encode("ascii"):
        cs ^= c
    return f"${body}*{cs:02X}\r\n"


def lat_lon(lat: float, lon: float):
    la, lo = abs(lat), abs(lon)
    lat_s = f"{int(la):02d}{(la - int(la)) * 60:07.4f},{'N' if lat >= 0 else 'S'}"
    lon_s = f"{int(lo):03d}{(lo - int(lo)) * 60:07.4f},{'E' if lon >= 0 else 'W'}"
    return lat_s, lon_s


def main() -> None:
    lat, lon = 46.5, -12.0  # Bay of Biscay approaches
    stw = 22.0
    t0 = 9 * 3600  # 09:00:00 UTC
    course = 90.0
    plan = [(120, 0.0), (300, 0.2), (120, 0.0), (300, -0.2), (120, 0.0)]
    lines = []
    t = 0
    for dur, rate in plan:
        for _ in range(dur):
            hh, mm, ss = (t0 + t) // 3600, (t0 + t) // 60 % 60, (t0 + t) % 60
            # Over ground: through-water velocity plus a 0.5 kn current setting east.
            vn = stw * math.cos(math.radians(course))
            ve = stw * math.sin(math.radians(course)) + 0.5
            sog = math.hypot(vn, ve)
            cog = math.degrees(math.atan2(ve, vn)) % 360.0
            la, lo = lat_lon(lat, lon)
            lines.append(nmea(f"GPRMC,{hh:02d}{mm:02d}{ss:02d}.00,A,{la},{lo},{sog:.1f},{cog:.1f},161226,1.5,W,A"))
            lines.append(nmea(f"HEHDT,{course:.1f},T"))
            lines.append(nmea(f"VDVHW,{course:.1f},T,,M,{stw:.1f},N,{stw * 1.852:.1f},K"))
            lat += vn / 3600.0 / 60.0
            lon += ve / 3600.0 / 60.0 / math.cos(math.radians(lat))
            course = (course + rate) % 360.0
            t += 1
    out = pathlib.Path(__file__).with_name("track.nmea")
    out.write_text("".join(lines))
    print(f"{out}: {len(lines)} sentences, {t} s")


if __name__ == "__main__":
    main()
