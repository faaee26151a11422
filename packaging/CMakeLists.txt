# The Debian package's documentation files, outside the /opt/synil prefix: a second CPack
# install project of scripts/make_deb.sh (the catkin workspace installs only under its prefix).
# CHANGELOG: the gzipped Debian changelog make_deb.sh writes for the package's version.
cmake_minimum_required(VERSION 3.10)
project(synil_deb_doc NONE)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/copyright ${CHANGELOG}
  DESTINATION /usr/share/doc/synil)
