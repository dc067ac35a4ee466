<ServerManagerConfiguration>
  <ProxyGroup name="internal_writers">
    <!-- ================================================================== -->
    <Proxy name="GatunWriterCore"
           class="vtkGatunWriter">
      <Documentation short_help="Internal proxy: vtkGatunWriter itself.">
        Writes one tetrahedral unstructured grid to a .gtn file. Used by the GatunWriter proxy.
      </Documentation>
      <StringVectorProperty name="FileName"
                            command="SetFileName"
                            number_of_elements="1">
        <Documentation>The name of the file to be written.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="KeepOriginalOrder"
                         command="SetKeepOriginalOrder"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Store what it takes to restore the original point order, cell order and per-cell vertex
          order. Off makes the file smaller; points and cells then come back in the codec's order,
          with every value still bit-exact for its point or cell.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TetrahedralizeOnWrite"
                         command="SetTetrahedralizeOnWrite"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Split non-tetrahedral cells into tetrahedra before writing. This is NOT lossless for the
          original cells: the file holds the tetrahedralization, cell data is repeated per
          tetrahedron and cells of dimension below 3 are dropped. Off, a grid with other cell
          types is refused with an error naming the first such cell.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TryGenericCompressors"
                         command="SetTryGenericCompressors"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Also try byte-shuffled zstd and lzma on every array and keep the smallest coding per
          array. Off writes faster and may be larger.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfPieces"
                         command="SetNumberOfPieces"
                         number_of_elements="1"
                         default_values="1">
        <IntRangeDomain name="range" min="1" max="32768" />
        <Documentation>
          Split the mesh into this many spatially compact pieces, each coded independently
          (1: one piece, a version-1 file). With several pieces each process of a parallel
          ParaView (pvserver or pvbatch under mpiexec) decodes only its share, and one process
          decodes the pieces on all its cores. Points on the cuts are stored once per piece, so
          more pieces make a somewhat larger file.
        </Documentation>
      </IntVectorProperty>
      <!-- End of GatunWriterCore -->
    </Proxy>
  </ProxyGroup>

  <ProxyGroup name="writers">
    <!-- ================================================================== -->
    <WriterProxy name="GatunWriter"
                 class="vtkFileSeriesWriter"
                 file_name_method="SetFileName"
                 base_proxygroup="internal_writers"
                 base_proxyname="FileSeriesWriter">
      <Documentation short_help="Write a tetrahedral unstructured grid as a losslessly compressed .gtn file.">
        Writes an unstructured grid of tetrahedra to a .gtn file, losslessly: the Gatun reader gives
        back the same points, cells and arrays, bit for bit. Grids with other cell types need
        TetrahedralizeOnWrite. Cannot be used for parallel writing.
      </Documentation>
      <SubProxy>
        <Proxy name="Writer"
               proxygroup="internal_writers"
               proxyname="GatunWriterCore" />
        <ExposedProperties>
          <Property name="KeepOriginalOrder" />
          <Property name="TetrahedralizeOnWrite" />
          <Property name="TryGenericCompressors" />
          <Property name="NumberOfPieces" />
        </ExposedProperties>
      </SubProxy>
      <InputProperty name="Input"
                     command="SetInputConnection"
                     panel_visibility="never">
        <DataTypeDomain name="input_type"
                        composite_data_supported="0">
          <DataType value="vtkUnstructuredGrid" />
        </DataTypeDomain>
        <Documentation>The unstructured grid to write.</Documentation>
      </InputProperty>
      <Hints>
        <WriterFactory extensions="gtn"
                       file_description="Gatun compressed tetrahedral mesh" />
      </Hints>
      <!-- End of GatunWriter -->
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
