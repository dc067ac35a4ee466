<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- ================================================================== -->
    <GatunReaderProxy name="GatunReader"
                 class="vtkGatunReader"
                 label="Gatun Reader">
      <Documentation short_help="Read a losslessly compressed tetrahedral mesh (.gtn)."
                     long_help="Reads a .gtn file into an unstructured grid of tetrahedra.">
        The Gatun reader decodes a .gtn file (a tetrahedral mesh compressed losslessly by the
        Gatun writer) into a vtkUnstructuredGrid with exactly the points, tetrahedra, point,
        cell and field data that were written. Only the selected point and cell arrays are
        decoded. In parallel, process 0 reads the whole mesh and the others get an empty grid.
      </Documentation>
      <StringVectorProperty name="FileName"
                            animateable="0"
                            command="SetFileName"
                            number_of_elements="1"
                            panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The .gtn file to read.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="PointArrayInfo"
                            information_only="1">
        <ArraySelectionInformationHelper attribute_name="Point" />
      </StringVectorProperty>
      <StringVectorProperty name="PointArrayStatus"
                            command="SetPointArrayStatus"
                            element_types="2 0"
                            information_property="PointArrayInfo"
                            number_of_elements="0"
                            number_of_elements_per_command="2"
                            repeat_command="1">
        <ArraySelectionDomain name="array_list">
          <RequiredProperties>
            <Property name="PointArrayInfo" function="ArrayList" />
          </RequiredProperties>
        </ArraySelectionDomain>
        <Documentation>The point arrays to decode (all by default).</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CellArrayInfo"
                            information_only="1">
        <ArraySelectionInformationHelper attribute_name="Cell" />
      </StringVectorProperty>
      <StringVectorProperty name="CellArrayStatus"
                            command="SetCellArrayStatus"
                            element_types="2 0"
                            information_property="CellArrayInfo"
                            number_of_elements="0"
                            number_of_elements_per_command="2"
                            repeat_command="1">
        <ArraySelectionDomain name="array_list">
          <RequiredProperties>
            <Property name="CellArrayInfo" function="ArrayList" />
          </RequiredProperties>
        </ArraySelectionDomain>
        <Documentation>The cell arrays to decode (all by default).</Documentation>
      </StringVectorProperty>

      <PropertyGroup label="Cell/Point Array Status"
                     name="CellPointArrayStatus"
                     panel_visibility="default"
                     panel_widget="ArrayStatus">
        <Property name="CellArrayInfo" />
        <Property name="CellArrayStatus" />
        <Property name="PointArrayInfo" />
        <Property name="PointArrayStatus" />
      </PropertyGroup>

      <IntVectorProperty name="ConsumersNeedMesh"
                         command="SetConsumersNeedMesh"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="never"
                         state_ignored="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Set by the proxy (vtkSMGatunReaderProxy), not by hand: 1 while a consumer of the
          reader needs the cells (a filter, a writer, a visible representation other than a
          Gatun Volume); the reader then gives the mesh even when a streaming Gatun Volume asks
          for its stand-in.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="LastOutputWasStreamingOnly"
                         command="GetLastOutputWasStreamingOnly"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>
          1 when the reader's current output is its streaming-only stand-in (points, no cells),
          made for the Gatun Volume representation's ray caster, which streams the file.
        </Documentation>
      </IntVectorProperty>

      <Hints>
        <ReaderFactory extensions="gtn"
                       file_description="Gatun compressed tetrahedral mesh" />
      </Hints>
      <!-- End of GatunReader -->
    </GatunReaderProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
