<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="TrianglesToQuads" class="vtkTriangleToQuadFilter" label="Triangles To Quads">
      <Documentation
        long_help="Convert a triangle surface mesh into a quad-dominant or a conforming all-quad mesh."
        short_help="Join triangle pairs into quads; make the mesh all-quad.">
Converts a triangle surface mesh into quads with the two-stage method of
"Automatic Generation of Quadrilateral Mesh From Triangular Mesh".

**Stage 1** joins pairs of neighbouring triangles into quads by an advancing
front that starts at the boundary edges (or, on a closed surface, at the
unpaired triangle of lowest id). Two triangles are joined only when their
normals differ by at most **Feature Angle**, their union is a strictly convex
quad whose quality (Gmsh's eta = 1 - max|90 - corner angle| / 90) is at least
**Minimum Quality**, and their values of the optional **Region Array** agree.
**Repair Leftovers** then re-pairs along alternating paths until as many
pairs are made as a maximum matching of the admissible pairs allows.

**Stage 2** (**All Quad Mode**) divides each isolated triangle into 3 quads
by joining its incentre to its edge midpoints. *Conforming* (the default)
also splits the fewest neighbouring quads needed to leave no hanging node;
*Hanging Nodes* is the paper's division with the neighbours untouched;
*Subdivide All* splits every quad into 4; *Keep Triangles* leaves the
isolated triangles (quad-dominant output).

The output keeps every input point, interpolates point data onto new points,
copies each cell's parent cell data and adds vtkOriginalCellIds,
vtkPairedCellIds, TriToQuadOrigin (cells) and HangingNode (points).

In parallel (pvserver, pvbatch under MPI) the ranks convert their pieces
together: seam edges are split on both sides or on neither, so the union is
conforming; seam points keep the same coordinates on every rank (smoothing
does not move them), and the output carries global point ids and ghost point
marks. Ghost cells of the input are dropped (their own rank converts them).
When the cuts leave isolated triangles, their ears (triangles with two seam
edges) move to the rank across, where they pair, and the pieces are
converted again; vtkOriginalProcessIds and vtkPairedProcessIds give the rank
whose input the cell ids refer to.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="cell" optional="1"/>
        <Documentation>
The triangle mesh to convert: polygonal data, or an unstructured grid whose
surface cells are converted (3D cells are skipped with a warning). Composite
data is converted block by block.
        </Documentation>
      </InputProperty>

      <IntVectorProperty name="PairingStrategy" label="Pairing Strategy"
        command="SetPairingStrategy" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Advancing Front"/>
          <Entry value="1" text="Greedy"/>
          <Entry value="2" text="Optimal"/>
        </EnumerationDomain>
        <Documentation>
How triangles are paired: *Advancing Front* (the paper: waves from the
boundary inwards), *Greedy* (best quality first over the whole mesh), or
*Optimal*: as many pairs as possible and then the best summed quality,
solved exactly with LEMON's maximum-weight matching. About ten times the
advancing front on a jittered grid; on Gmsh's frontal-Delaunay square
(well-shaped triangles) 5.0 s at 100 thousand triangles, and at a million
it ran for 12 minutes and then crashed. So above 200,000 triangles the
filter warns and uses the advancing front with the repair, which pairs as
many triangles (a maximum matching), though not with the best summed
quality.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="FeatureAngle" label="Feature Angle"
        command="SetFeatureAngle" number_of_elements="1" default_values="30">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>
Largest angle, in degrees, between the normals of two triangles that may be
joined. Creases sharper than this are never crossed. 180 ignores creases.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="MinimumQuality" label="Minimum Quality"
        command="SetMinimumQuality" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>
Smallest quality eta of a joined quad (1 for a rectangle, 0 when a corner
reaches 0 or 180 degrees). Whatever its value, joined quads are strictly
convex (every corner between 1 and 179 degrees). Raise it (0.3 to 0.5) for
better-shaped quads at the cost of more isolated triangles.
        </Documentation>
      </DoubleVectorProperty>

      <StringVectorProperty name="RegionArray" label="Region Array"
        command="SetRegionArrayName" number_of_elements="1" default_values="None"
        panel_visibility="advanced">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array"
          none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
Optional cell array of region or material ids: triangles with different
values are never joined. *None* ignores regions.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="RepairLeftovers" label="Repair Leftovers"
        command="SetRepairLeftovers" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
Re-pair isolated triangles along alternating paths after the pairing, so
that as many pairs are made as in a maximum matching of the admissible pairs
(the Optimal strategy's count; on Gmsh's frontal squares of 10 thousand to 4
million triangles no triangle is left). In Conforming mode the triangles left
on a closed part of the surface are moved next to each other, so that their
T-join path is short. Off reproduces the paper's stage 1 exactly.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="AllQuadMode" label="All Quad Mode"
        command="SetAllQuadMode" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="1" text="Conforming"/>
          <Entry value="2" text="Hanging Nodes"/>
          <Entry value="3" text="Subdivide All"/>
          <Entry value="4" text="Flip Walks"/>
          <Entry value="0" text="Keep Triangles"/>
        </EnumerationDomain>
        <Documentation>
What happens to the triangles stage 1 leaves isolated. *Conforming*: divided
into 3 quads each, with the fewest neighbouring quads split so that no
hanging node remains (an all-quad, conforming mesh). *Hanging Nodes*: the
paper's division, neighbours untouched; hanging nodes are marked in the
HangingNode point array. *Subdivide All*: every quad into 4 and every
isolated triangle into 3. *Flip Walks*: isolated triangles move through
the quads (a triangle and a quad re-divided into a quad and a triangle one
step further) until two meet and are joined: all quads on the input's own
points, no point added, never across a crease or region border; walked quads
are strictly convex as pairs must be and, where they can be, no worse than the
quads they replace (TriToQuadOrigin 5, vtkOriginalCellIds the input triangle
under the quad's centroid). Triangles no walk reaches are
divided as in Conforming. *Keep Triangles*: a quad-dominant mesh.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="InteriorPoint" label="Interior Point"
        command="SetInteriorPoint" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Incenter"/>
          <Entry value="1" text="Centroid"/>
        </EnumerationDomain>
        <Documentation>
The point where the 3 quads of a divided triangle meet: its incentre (the
paper) or its centroid.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="Smoothing" label="Smoothing"
        command="SetSmoothing" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="New Points"/>
          <Entry value="2" text="All Points"/>
        </EnumerationDomain>
        <Documentation>
The quality stage: points move on the input surface to make the quads
squarer. *New Points* (default): only the points the conversion added, so
every input point keeps its id and position. *All Points*: input points too,
except where the boundary or a feature curve turns or branches (the best
quads). *Off*: points stay where the conversion placed them. Moved points
stay on the input triangles (their point data are interpolated there),
points on the boundary or a feature edge slide along it, and a move is kept
only if the worst quad around the point gets no worse.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SmoothingIterations" label="Smoothing Iterations"
        command="SetSmoothingIterations" number_of_elements="1" default_values="5"
        panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>
Passes of the quality stage over the movable points (it stops earlier when
a pass moves no point). With All Points, then at most as many steps that
move all the points together (the passes left unused, then while a step
still pays).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="ComputeQuality" label="Compute Quality"
        command="SetComputeQuality" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
Add per-cell quality arrays to colour by and threshold on: QuadQuality (the
pairing's eta; NaN on triangles), and vtkMeshQuality's ScaledJacobian,
AspectRatio, MinimumAngle and MaximumAngle. The field data then also holds
QuadQualityMinimum, QuadQualityMean, ScaledJacobianMinimum and
AcceptableQuads (scaled Jacobian at least 0.3, angles within 45..135 degrees).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="MergePoints" label="Merge Points"
        command="SetMergePoints" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>
Merge coincident points (within Merge Tolerance) before pairing, as a raw STL
file needs: its triangles share no points, so no two can be joined. Merged
duplicates stay in the output as unused points.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="MergeTolerance" label="Merge Tolerance"
        command="SetMergeTolerance" number_of_elements="1" default_values="1e-6"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="MergePoints" value="1"/>
        </Hints>
        <Documentation>
Tolerance of Merge Points, as a fraction of the bounding-box diagonal.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="OutputPointsPrecision" label="Output Points Precision"
        command="SetOutputPointsPrecision" number_of_elements="1" default_values="2"
        panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Single"/>
          <Entry value="1" text="Double"/>
          <Entry value="2" text="Same as input"/>
        </EnumerationDomain>
        <Documentation>
Precision of the output points. Same as input keeps the input's, except that integer coordinates
give double-precision points once points are added or moved (they cannot hold midpoints).
        </Documentation>
      </IntVectorProperty>

      <Hints>
        <ShowInMenu category="TriToQuad"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
