# Writes the AppStream metainfo from its template (cmake -P, also run by scripts/package-check):
#   cmake -DIN=...metainfo.xml.in -DOUT=... -DVERSION=0.1.0 -DDATE=YYYY-MM-DD [-DURL=https://...] -P make-metainfo.cmake
# Screenshots and the homepage need a public web address (AppStream accepts only http(s) URLs for
# them): without URL they are left out rather than pointed at a made-up place.
foreach(v IN ITEMS IN OUT VERSION DATE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "make-metainfo.cmake: -D${v}=... is required")
  endif()
endforeach()

set(SYNERGY_METAINFO_URLS "")
if(URL)
  string(REGEX REPLACE "/+$" "" URL "${URL}")
  set(img "${URL}/raw/main/docs/images")
  string(CONCAT SYNERGY_METAINFO_URLS
    "  <url type=\"homepage\">${URL}</url>\n"
    "  <url type=\"bugtracker\">${URL}/issues</url>\n"
    "  <screenshots>\n"
    "    <screenshot type=\"default\">\n"
    "      <caption>Four avatars meeting and changing emotion</caption>\n"
    "      <image>${img}/studio.png</image>\n"
    "    </screenshot>\n"
    "    <screenshot>\n"
    "      <caption>Twenty avatars whose oscillators are coupled into lock-step</caption>\n"
    "      <image>${img}/lockstep-crowd.png</image>\n"
    "    </screenshot>\n"
    "    <screenshot>\n"
    "      <caption>A frame of a video exported with synergy render</caption>\n"
    "      <image>${img}/render-frame.png</image>\n"
    "    </screenshot>\n"
    "  </screenshots>\n")
endif()
set(SYNERGY_VERSION "${VERSION}")
set(SYNERGY_RELEASE_DATE "${DATE}")
configure_file("${IN}" "${OUT}" @ONLY)
