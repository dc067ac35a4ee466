<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ================================================================== -->
    <!-- ParaView's unstructured-grid volume representation (its SI class, its four mapper
         sub-proxies and all its properties are inherited) with vtkGatunStreamingRayCaster
         registered as a fifth mapper and active by default. -->
    <RepresentationProxy name="GatunVolumeRepresentation"
                         class="vtkGatunVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation>
        Volume rendering of tetrahedral meshes with Gatun's streaming ray caster, which renders
        from the compressed mesh, decoding tetrahedra as the rays need them.
      </Documentation>
      <!-- override="1": a property of the base proxy redefined here (without it ParaView 5.11
           crashes while merging the definitions). -->
      <StringVectorProperty name="SelectMapper"
                            override="1"
                            command="SetActiveVolumeMapper"
                            default_values="Gatun streaming ray cast"
                            number_of_elements="1">
        <StringListDomain name="list">
          <String value="Gatun streaming ray cast" />
          <String value="Projected tetra" />
          <String value="Z sweep" />
          <String value="Bunyk ray cast" />
          <String value="Resample To Image" />
        </StringListDomain>
        <Documentation>The volume mapper (the Gatun streaming ray cast by default).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="GatunIntegrator"
                         label="Gatun Integrator"
                         command="SetGatunIntegrator"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Exact" />
          <Entry value="1" text="Sampled" />
        </EnumerationDomain>
        <Documentation>
          Exact: the closed-form integral of each piece of a ray; Sampled: samples at
          GatunSampleDistance.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GatunSampleDistance"
                            label="Gatun Sample Distance"
                            command="SetGatunSampleDistance"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Sample spacing of the Sampled integrator, in world units (0: a quarter of the scalar
          opacity unit distance).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GatunNumberOfThreads"
                         label="Gatun Threads"
                         command="SetGatunNumberOfThreads"
                         number_of_elements="1"
                         default_values="2">
        <IntRangeDomain name="range" min="1" max="64" />
        <Documentation>Threads that cast the image in that many bands of rows; a band that runs out of tetrahedra decodes the next batch.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GatunMaximumRayMemory"
                            label="Gatun Maximum Ray Memory (MiB)"
                            command="SetGatunMaximumRayMemory"
                            number_of_elements="1"
                            default_values="64">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Most memory for the rays in flight (0: no bound). An image whose rays need more is
          rendered in slabs of rows, one pass over the data each.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GatunUseDepthBuffer"
                         label="Gatun Use Depth Buffer"
                         command="SetGatunUseDepthBuffer"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Stop the rays at opaque geometry already drawn.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GatunStreamFromFile"
                         label="Gatun Stream From File"
                         command="SetGatunStreamFromFile"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          When the input is a Gatun reader, ask it for a light stand-in (points, no cells, the
          file's name) instead of the mesh, and let the ray caster stream the .gtn file itself:
          no uncompressed copy of the mesh is kept. Off: the ray caster encodes the delivered
          grid in memory. No effect on other inputs.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GatunStreamingRequested"
                         command="GetGatunRequestedStreamingOnly"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>1 when the last update asked the Gatun reader for its streaming-only stand-in.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GatunRenderedFromFile"
                         command="GetGatunLastRenderFromFile"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>1 when the ray caster's last render streamed a .gtn file (0: an encoded grid).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GatunNumberOfEncodes"
                         command="GetGatunNumberOfEncodes"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>How many times the ray caster encoded an input grid.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GatunRenderSucceeded"
                         command="GetGatunLastRenderSucceeded"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>1 when the ray caster's last render drew an image.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GatunLastImageSampleDistance"
                            command="GetGatunLastImageSampleDistance"
                            information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The ray caster's last image sample distance: 1 for a ray per pixel,
          more when AutoAdjustSampleDistances cast fewer rays to fit the allocated time.</Documentation>
      </DoubleVectorProperty>
      <!-- End of GatunVolumeRepresentation -->
    </RepresentationProxy>

    <!-- ================================================================== -->
    <!-- "Gatun Volume" in the representation list of unstructured grids, next to "Volume",
         sharing its colour map, opacity function and other volume settings. -->
    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="GatunVolumeRepresentation" text="Gatun Volume" />
      <SubProxy>
        <Proxy name="GatunVolumeRepresentation"
               proxygroup="representations"
               proxyname="GatunVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="SelectMapper" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Gatun Volume Rendering">
            <Property name="GatunIntegrator" />
            <Property name="GatunSampleDistance" />
            <Property name="GatunNumberOfThreads" panel_visibility="advanced" />
            <Property name="GatunMaximumRayMemory" panel_visibility="advanced" />
            <Property name="GatunUseDepthBuffer" panel_visibility="advanced" />
            <Property name="GatunStreamFromFile" panel_visibility="advanced" />
            <Property name="GatunStreamingRequested" panel_visibility="never" />
            <Property name="GatunRenderedFromFile" panel_visibility="never" />
            <Property name="GatunNumberOfEncodes" panel_visibility="never" />
            <Property name="GatunRenderSucceeded" panel_visibility="never" />
            <Property name="GatunLastImageSampleDistance" panel_visibility="never" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Gatun Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
