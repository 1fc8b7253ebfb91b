<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security permissions of the 'observer' identity (OMG DDS Security 1.1, section 9.4.1.3).
     For watching a secured system (airpath topic list/echo/hz --secure DIR): reads every topic,
     publishes none.
     tools/make_certs fills in the subject (that of the identity certificate) and the validity,
     and signs the result with the permissions CA into DIR/observer/permissions.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="observer">
      <subject_name>@SUBJECT@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <subscribe>
          <topics>
            <topic>*</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
