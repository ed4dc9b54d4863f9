<?xml version="1.0"?>
<package format="2">
  <name>auvms_drake</name>
  <version>0.1.0</version>
  <description>Planar autonomous underwater vehicle-manipulator system (Londhe et al. 2017, Appendix A).</description>
  <maintainer email="auvms-drake@example.org">auvms-drake</maintainer>
  <license>BSD-3-Clause</license>
</package>
