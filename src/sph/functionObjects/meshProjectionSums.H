/*---------------------------------------------------------------------------*\
  sph4foam: the per-cell sums of a projection of particles onto an OpenFOAM
  mesh (the arithmetic of the meshProjection function object).

Description
    projectionMesh: the mesh as the particles see it.
        3D case, planar       a particle at x is in the cell holding x; the
                              cell's measure is its volume V_c
        2D case, planar       the mesh is one cell thick in z (blockMesh with
                              empty front and back): a particle (x, y) is placed
                              on the mesh's mid-plane; the measure is the cell's
                              area A_c = V_c / thickness (the particles' volumes
                              are per unit depth)
        axisymmetric (3D)     a particle at x is mapped to (r, z) about the axis
                              (origin o, unit axis a): z = (x - o).a,
                              r = |(x - o) - z a|; the mesh is planar, one cell
                              thick, x = r >= 0, y = z, and the cell's measure is
                              its crown volume 2 pi r_c A_c (Pappus; r_c the
                              x of the cell centre, which for a prism is the
                              centroid of its section, the paper's dV(r, z) of
                              Eq. 21); velocities map to (u_r, u_z, u_theta),
                              u_theta = (a x e_r).u
    Sums (Eq. 21 without the time weight), per phase k and cell c, of the
    contributions f_pc of the particles p of phase k:
        V  = sum f V_p     (V_p = m_p / rho_p)
        n  = sum f         (deposit: the number of particles)
        M  = sum f m_p,    MU = sum f m_p u_p
    and, when the means need them, the same sums weighted by |u_p| (Eq. 22's
    weight before its normalisation: wV, wn, wM, wMU); only the sums of the
    fields asked for (projectionRequest). The contribution is
        deposit   f = 1 in the cell that holds the particle, 0 elsewhere
        kernel    f = W(x_c - x_p, h), the model's kernel at the cell centre
                  (planar only: the particles, binned and copied in bin
                  order, are searched around each cell centre; a cell's sums
                  are then added by one thread)
    Every sum goes through exactSums bounded by an exact reduceMax of its
    terms, so the sums are the same, bit for bit, on any number of ranks and
    threads, in any particle order.
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellLocator.H"
#include "particleFields.H"
#include "sphModel.H"

#include <memory>
#include <vector>

namespace sph
{

class projectionMesh
{
public:
    //- axisymmetric: about origin and axis (normalised here)
    projectionMesh(const foam::polyMesh& mesh, int dim, bool axisymmetric, const Vec3& origin, const Vec3& axis);

    const foam::polyMesh& mesh() const { return mesh_; }
    const foam::cellLocator& locator() const { return *locator_; }
    label nCells() const { return mesh_.nCells(); }
    bool axisymmetric() const { return axisymmetric_; }

    //- The point of the mesh a particle at x maps to
    Vec3 toMesh(const Vec3& x) const;
    //- Its velocity in the mesh's frame
    Vec3 velocityToMesh(const Vec3& x, const Vec3& u) const;
    //- V_c (3D), A_c (2D) or 2 pi r_c A_c (axisymmetric)
    const std::vector<scalar>& measure() const { return measure_; }
    //- The cell's size in Eq. 22: sqrt(dr dz) = sqrt(A_c) (2D, axisymmetric), V_c^(1/3) (3D)
    const std::vector<scalar>& cellLength() const { return length_; }
    //- The mesh's extent in z (2D and axisymmetric: its thickness)
    scalar thickness() const { return thickness_; }
    //- Is a mesh point inside the mesh's bounding box?
    bool inBox(const Vec3& p) const;
    //- Is every point of the mesh on its front or back plane (one cell thick in z)?
    bool oneCellThick() const;

private:
    const foam::polyMesh& mesh_;
    std::unique_ptr<foam::cellLocator> locator_;
    int dim_;
    bool axisymmetric_;
    Vec3 origin_, axis_;
    Vec3 lo_, hi_;
    scalar thickness_ = 1, zMid_ = 0;
    std::vector<scalar> measure_, length_;
};

//- The sums of one sample, per slot k*nCells + c (k the index in the selected phases)
struct projectionSums
{
    std::vector<scalar> V, n, M;
    std::vector<Vec3> MU;
    std::vector<scalar> wV, wn, wM;        // weighted by |u_p| (filled when asked for)
    std::vector<Vec3> wMU;
    long long nProjected = 0;              // particles of the selected phases (all ranks)
    long long nOutside = 0;                // of them, outside the mesh (all ranks)
};

enum class projectionMethod { deposit, kernel };

//- The sums a projection needs: alpha (V; with the means n too), U (M, MU), the
//  means (n, and the |u|-weighted sums of the fields asked for). Those not
//  needed are left empty.
struct projectionRequest
{
    bool alpha = true, U = true, means = false;
};

//- Project the fluid particles of the phases phaseSlot maps to a slot (>= 0) onto
//  the mesh. Collective (exact reductions).
projectionSums projectParticles(const projectionMesh& pm, const sphModel& model, const particleFields& P,
                                const std::vector<int>& phaseSlot, int nSlotPhases, projectionMethod method,
                                const projectionRequest& request);

} // namespace sph
